// test/node: a configurable component for testing the framework itself. It reads and writes
// any scalars named in its configuration and logs the exact step times and input values it
// saw, so scheduler tests can check order, sub-stepping and lagging.
#include "components/test/test_node.hpp"

#include <filesystem>

namespace vb::testing {
namespace {

const Choices<Role> kRoles{"test/node", "role",
                           {{"solver", Role::solver}, {"observer", Role::observer}, {"source", Role::source}}};

}  // namespace

TestNode::TestNode(const std::string&, const ConfigView& cfg)
    : period_(cfg.number("dt")), inputs_(cfg.strings("reads")), outputs_(cfg.strings("writes")),
      offset_(cfg.number("offset")) {
  role_ = cfg.choice("role", kRoles);
  if (cfg.has("input_file") && !std::filesystem::exists(cfg.resolve_path("input_file")))
    cfg.fail("input_file", "file '" + cfg.resolve_path("input_file") + "' not found");
}

std::vector<DataPort> TestNode::reads() const {
  std::vector<DataPort> out;
  for (const auto& n : inputs_) out.push_back(port<double>(n));
  return out;
}

std::vector<DataPort> TestNode::writes() const {
  std::vector<DataPort> out;
  for (const auto& n : outputs_) out.push_back(port<double>(n));
  return out;
}

void TestNode::setup(SetupContext& ctx) {
  for (const auto& n : inputs_) in_.push_back(&ctx.data.get<double>(n));
  for (const auto& n : outputs_) {
    out_.push_back(&ctx.data.get<double>(n));
    *out_.back() = offset_;
  }
}

void TestNode::advance(const StepInfo& step) {
  Record r{step.t_begin, step.t_end, step.step, {}};
  double sum = offset_;
  for (const double* v : in_) {
    r.inputs.push_back(*v);
    sum += *v;
  }
  // Each output becomes "own end time + sum of inputs": values reveal when and what was read.
  for (double* o : out_) *o = step.t_end + sum;
  log_.push_back(std::move(r));
}

void TestNode::save_state(StateArchive& a) const {
  std::vector<double> values;
  for (const double* o : out_) values.push_back(*o);
  a.put("outputs", values);
  a.put_int("steps", std::int64_t(log_.size()));
}

void TestNode::load_state(const StateArchive& a) {
  const auto& values = a.reals("outputs");
  for (std::size_t i = 0; i < out_.size() && i < values.size(); ++i) *out_[i] = values[i];
}

VIBROBED_REGISTER_COMPONENT(TestNode, "test/node", "test-only: reads and writes named scalars, logs its step times");

}  // namespace vb::testing
