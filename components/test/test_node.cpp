// test/node: a configurable component for testing the framework itself. It reads and writes
// any scalars named in its configuration and logs the exact step times and input values it
// saw, so scheduler tests can check order, sub-stepping and lagging. With fail_at it fails there,
// on every rank or on fail_rank only (a failure one rank meets must stop every rank: issue 13).
#include "components/test/test_node.hpp"

#include <filesystem>

#include "framework/parallel/ranks.hpp"

namespace vb::testing {
namespace {

const Choices<Role> kRoles{"test/node", "role",
                           {{"solver", Role::solver}, {"observer", Role::observer}, {"source", Role::source}}};

}  // namespace

TestNode::TestNode(const std::string&, const ConfigView& cfg)
    : period_(cfg.number("dt")), offset_(cfg.number("offset")) {
  for (const auto& n : cfg.strings("reads")) in_.push_back(input<double>(n));
  for (const auto& n : cfg.strings("writes")) out_.push_back(output<double>(n));
  role_ = cfg.choice("role", kRoles);
  if (cfg.has("input_file") && !std::filesystem::exists(cfg.resolve_path("input_file")))
    cfg.fail("input_file", "file '" + cfg.resolve_path("input_file") + "' not found");
  if (cfg.has("fail_at") && (!cfg.has("fail_rank") || cfg.integer("fail_rank") == parallel::rank()))
    fail_at_ = cfg.number("fail_at");
}

void TestNode::setup(SetupContext&) {
  for (const auto& o : out_) *o = offset_;
}

void TestNode::advance(const StepInfo& step) {
  if (fail_at_ >= 0.0 && step.t_end >= fail_at_) throw RunError("the failure asked for by fail_at");
  Record r{step.t_begin, step.t_end, step.step, {}};
  double sum = offset_;
  for (const auto& v : in_) {
    r.inputs.push_back(*v);
    sum += *v;
  }
  // Each output becomes "own end time + sum of inputs": values reveal when and what was read.
  for (const auto& o : out_) *o = step.t_end + sum;
  log_.push_back(std::move(r));
}

void TestNode::save_state(StateArchive& a) const {
  std::vector<double> values;
  for (const auto& o : out_) values.push_back(*o);
  a.put("outputs", values);
  a.put_int("steps", std::int64_t(log_.size()));
}

void TestNode::load_state(const StateArchive& a) {
  const auto& values = a.reals("outputs");
  for (std::size_t i = 0; i < out_.size() && i < values.size(); ++i) *out_[i] = values[i];
}

VIBROBED_REGISTER_COMPONENT(TestNode, "test/node", "test-only: reads and writes named scalars, logs its step times");

}  // namespace vb::testing
