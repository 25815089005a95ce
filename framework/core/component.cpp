#include "framework/core/component.hpp"

#include <algorithm>

namespace vb {

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

void ComponentRegistry::add(ComponentInfo info) {
  if (find(info.type)) throw std::logic_error("component type '" + info.type + "' registered twice");
  infos_.push_back(std::move(info));
  std::sort(infos_.begin(), infos_.end(), [](const auto& a, const auto& b) { return a.type < b.type; });
}

const ComponentInfo* ComponentRegistry::find(const std::string& type) const {
  for (const auto& i : infos_)
    if (i.type == type) return &i;
  return nullptr;
}

std::vector<std::string> ComponentRegistry::types() const {
  std::vector<std::string> out;
  for (const auto& i : infos_) out.push_back(i.type);
  return out;
}

std::unique_ptr<Component> ComponentRegistry::create(const std::string& type, const std::string& name,
                                                     const ConfigView& cfg) const {
  const ComponentInfo* info = find(type);
  if (!info) throw std::logic_error("unknown component type " + type);
  auto c = info->factory(name, cfg);
  c->name_ = name;
  c->type_ = type;
  return c;
}

void throw_unbound_port(const PortRecord& rec) {
  throw std::logic_error("data '" + rec.name + "' is used before the scheduler bound it (or was never declared)");
}

void Component::check_declaration(const PortRecord& rec) const {
  for (const auto& p : ports_)
    if (p->name == rec.name && p->output == rec.output)
      throw std::logic_error("a component declares " + std::string(rec.output ? "output" : "input") + " '" + rec.name +
                             "' twice" + (rec.output ? "" : " with different types or timings"));
}

std::vector<DataPort> Component::reads() const {
  std::vector<DataPort> out;
  for (const auto& p : ports_)
    if (!p->output) out.push_back({p->name, p->type_name, p->read == Read::lagged});
  return out;
}

std::vector<DataPort> Component::writes() const {
  std::vector<DataPort> out;
  for (const auto& p : ports_)
    if (p->output) out.push_back({p->name, p->type_name, false});
  return out;
}

PortRecord* Component::find_input(const std::string& name) const {
  for (const auto& p : ports_)
    if (!p->output && p->name == name) return p.get();
  return nullptr;
}

namespace {
bool g_check_mode = false;
}
bool check_mode() { return g_check_mode; }
void set_check_mode(bool on) { g_check_mode = on; }

std::string schema_file_for(const std::string& type) {
  std::string f = type;
  std::replace(f.begin(), f.end(), '/', '.');
  return "components/" + f + ".json";
}

}  // namespace vb
