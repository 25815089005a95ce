#include "framework/config/config_view.hpp"

#include <filesystem>
#include <stdexcept>

namespace vb {

const nlohmann::json& ConfigView::raw(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  return (*node_)[key];
}

double ConfigView::number(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_number()) fail(key, "expected a number, found " + v.dump());
  return v.get<double>();
}

std::int64_t ConfigView::integer(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, found " + v.dump());
  return v.get<std::int64_t>();
}

bool ConfigView::boolean(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_boolean()) fail(key, "expected true or false, found " + v.dump());
  return v.get<bool>();
}

std::string ConfigView::string(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_string()) fail(key, "expected a string, found " + v.dump());
  return v.get<std::string>();
}

std::vector<double> ConfigView::numbers(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_array()) fail(key, "expected a list of numbers, found " + v.dump());
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number()) fail(key, "expected a list of numbers, found " + v.dump());
    out.push_back(x.get<double>());
  }
  return out;
}

std::vector<std::string> ConfigView::strings(const std::string& key) const {
  if (!has(key)) return {};
  const auto& v = raw(key);
  if (v.is_string()) return {v.get<std::string>()};
  if (!v.is_array()) fail(key, "expected a list of names, found " + v.dump());
  std::vector<std::string> out;
  for (const auto& x : v) {
    if (!x.is_string()) fail(key, "expected a list of names, found " + v.dump());
    out.push_back(x.get<std::string>());
  }
  return out;
}

void ConfigView::check_choice_table(const std::string& key, const std::string& component,
                                    const std::vector<std::string>& keys) const {
  const std::string full = key_path(key);
  for (const auto& k : keys)
    if (choice_key_matches(full, k)) return;
  throw std::logic_error("choice table of '" + component + "' for " + quoted_list(keys) + " used to decode '" + full + "'");
}

void ConfigView::fail_choice(const std::string& key, const std::string& value, const std::vector<std::string>& names) const {
  fail(key, "unknown value \"" + value + "\"; the values this build knows: " + quoted_list(names));
}

ConfigView ConfigView::child(const std::string& key) const { return {raw(key), key_path(key), *marks_}; }

ConfigView ConfigView::item(std::size_t i) const {
  return {(*node_).at(i), SourceMap::index(path_, i), *marks_};
}

std::vector<std::string> ConfigView::keys() const {
  std::vector<std::string> out;
  if (node_->is_object())
    for (auto it = node_->begin(); it != node_->end(); ++it) out.push_back(it.key());
  return out;
}

std::string ConfigView::resolve_path(const std::string& key) const {
  namespace fs = std::filesystem;
  fs::path p = string(key);
  if (p.is_relative()) {
    const std::string file = location(key).file;
    if (!file.empty() && file.find("command line") != 0) p = fs::path(file).parent_path() / p;
  }
  return p.lexically_normal().string();
}

}  // namespace vb
