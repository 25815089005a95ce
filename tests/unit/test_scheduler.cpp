// Scheduler: deterministic order, cycles, lagged edges, multi-rate sub-stepping with exact times.
#include <gtest/gtest.h>

#include "components/test/test_node.hpp"
#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace {

using testing::TestNode;

std::unique_ptr<Simulation> make(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  auto sim = std::make_unique<Simulation>(resolve_pipeline_text(yaml, "sched.yaml", sets));
  sim->setup(nullptr);
  return sim;
}

std::vector<std::string> order_names(const Simulation& sim) {
  std::vector<std::string> out;
  for (std::size_t i : sim.schedule().order) out.push_back(sim.schedule().components[i].name);
  return out;
}

TEST(Scheduler, OrdersByDataFlowNotByDeclaration) {
  auto sim = make(R"(run: {end_time: 0.001}
components:
  probe: {type: test/node, role: observer, dt: 0.001, reads: [c]}
  third: {type: test/node, reads: [b], writes: [c]}
  first: {type: test/node, writes: [a]}
  second: {type: test/node, reads: [a], writes: [b]}
  independent: {type: test/node, writes: [z]}
)");
  // Ties between components that are free to run are broken by name.
  EXPECT_EQ(order_names(*sim), (std::vector<std::string>{"first", "independent", "second", "third", "probe"}));
}

TEST(Scheduler, OrderIsDeterministicAcrossBuilds) {
  const char* yaml = R"(run: {end_time: 0.001}
components:
  d: {type: test/node, writes: [w]}
  c: {type: test/node, writes: [v]}
  b: {type: test/node, reads: [v, w], writes: [u]}
  a: {type: test/node, writes: [t]}
)";
  const auto first = order_names(*make(yaml));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(order_names(*make(yaml)), first);
  EXPECT_EQ(first, (std::vector<std::string>{"a", "c", "d", "b"}));
}

TEST(Scheduler, MultiRateSubSteppingWithExactTimes) {
  // 100 DEM steps of 1e-6 s inside each 1e-4 s gas step, probes every 2e-4 s (scaled down
  // from the paper's 0.02 s so the test stays fast).
  auto sim = make(R"(run: {end_time: 4.0e-4}
components:
  gas: {type: test/node, dt: 1.0e-4, reads: [dem_out], writes: [gas_out], lagged: [dem_out]}
  dem: {type: test/node, dt: 1.0e-6, reads: [gas_out], writes: [dem_out], lagged: [gas_out]}
  probe: {type: test/node, role: observer, dt: 2.0e-4, reads: [dem_out, gas_out]}
)");
  sim->run();
  auto& dem = dynamic_cast<TestNode&>(*sim->find("dem"));
  auto& gas = dynamic_cast<TestNode&>(*sim->find("gas"));
  auto& probe = dynamic_cast<TestNode&>(*sim->find("probe"));
  ASSERT_EQ(dem.log().size(), 400u);
  ASSERT_EQ(gas.log().size(), 4u);
  ASSERT_EQ(probe.log().size(), 3u);  // t = 0, 2e-4, 4e-4
  for (std::size_t n = 0; n < dem.log().size(); ++n) {
    // Each DEM step sees its own exact interval, computed from integer ticks.
    EXPECT_EQ(dem.log()[n].t_begin, double(n) * 1e-6);
    EXPECT_EQ(dem.log()[n].t_end, double(n + 1) * 1e-6);
    EXPECT_EQ(dem.log()[n].step, std::int64_t(n + 1));
  }
  // DEM reads the gas lagged: DEM sub-steps 1..100 see the initial gas value (0), sub-steps
  // 101..200 the result of the first gas step (its end time 1e-4 plus what it read).
  EXPECT_EQ(dem.log()[0].inputs[0], 0.0);
  EXPECT_EQ(dem.log()[99].inputs[0], 0.0);
  EXPECT_EQ(dem.log()[100].inputs[0], gas.log()[0].t_end + gas.log()[0].inputs[0]);
  EXPECT_EQ(dem.log()[199].inputs[0], dem.log()[100].inputs[0]);
  // The gas reads the DEM lagged too: each gas step sees the DEM as it was at the step's start
  // (a copy taken then, since the gas runs at the end of its step), never the 100 sub-steps
  // that ran meanwhile. (The old rule let the names decide: "dem" < "gas" gave 100 steps later.)
  auto dem_value_at_step = [&](std::size_t n) { return dem.log()[n].t_end + dem.log()[n].inputs[0]; };
  EXPECT_EQ(gas.log()[0].inputs[0], 0.0);
  for (std::size_t k = 1; k < gas.log().size(); ++k) EXPECT_EQ(gas.log()[k].inputs[0], dem_value_at_step(100 * k - 1)) << k;
  for (std::size_t k = 0; k < gas.log().size(); ++k) {
    EXPECT_EQ(gas.log()[k].t_begin, double(k) * 100 * 1e-6);
    EXPECT_EQ(gas.log()[k].t_end, double(k + 1) * 100 * 1e-6);
  }
  EXPECT_EQ(probe.log()[0].t_end, 0.0);
  EXPECT_EQ(probe.log()[2].t_end, 400 * 1e-6);
}

// The same multi-rate graph under other names and in another declaration order: every value seen
// must be identical, because what a read sees is defined by its kind, not by the order.
TEST(Scheduler, LaggedValuesDoNotDependOnNamesOrDeclarationOrder) {
  auto logs = [](const std::string& gas, const std::string& dem, bool reversed) {
    const std::string g = "  " + gas + ": {type: test/node, dt: 1.0e-4, reads: [dem_out], writes: [gas_out], lagged: [dem_out]}\n";
    const std::string d = "  " + dem + ": {type: test/node, dt: 1.0e-6, reads: [gas_out], writes: [dem_out], lagged: [gas_out]}\n";
    auto sim = make("run: {end_time: 3.0e-4}\ncomponents:\n" + (reversed ? d + g : g + d));
    sim->run();
    std::vector<double> seen;
    for (const auto* name : {&gas, &dem})
      for (const auto& r : dynamic_cast<TestNode&>(*sim->find(*name)).log()) seen.insert(seen.end(), r.inputs.begin(), r.inputs.end());
    return seen;
  };
  const auto reference = logs("gas", "dem", false);
  EXPECT_EQ(logs("a_gas", "z_dem", false), reference);
  EXPECT_EQ(logs("z_gas", "a_dem", true), reference);
  EXPECT_EQ(logs("gas", "dem", true), reference);
}

// Explicit coupling as test nodes: a coupling at the gas step reads the particles and the gas
// lagged and writes a force the DEM reads in the same step; the gas reads the coupling's
// reaction in the same step. The coupling must run at the start of its step, so the force of
// t_n (made from the particles and the gas at t_n) acts over the DEM steps of [t_n, t_n+1], from
// the very first one, and the gas step over [t_n, t_n+1] sees the same coupling step.
TEST(Scheduler, ExplicitCouplingActsOverItsOwnInterval) {
  auto sim = make(R"(run: {end_time: 3.0e-4}
components:
  coupling: {type: test/node, dt: 1.0e-4, reads: [dem_out, gas_out], writes: [force], lagged: [dem_out, gas_out]}
  dem: {type: test/node, dt: 1.0e-6, reads: [force], writes: [dem_out]}
  gas: {type: test/node, dt: 1.0e-4, reads: [force], writes: [gas_out]}
)");
  sim->run();
  auto& coupling = dynamic_cast<TestNode&>(*sim->find("coupling"));
  auto& dem = dynamic_cast<TestNode&>(*sim->find("dem"));
  auto& gas = dynamic_cast<TestNode&>(*sim->find("gas"));
  ASSERT_EQ(coupling.log().size(), 3u);
  ASSERT_EQ(dem.log().size(), 300u);
  ASSERT_EQ(gas.log().size(), 3u);
  for (std::size_t n = 0; n < 3; ++n) {
    const auto& c = coupling.log()[n];
    EXPECT_EQ(c.t_begin, double(100 * n) * 1e-6);
    // Lagged: the DEM and the gas as they were at the coupling step's start.
    const double dem_at_start = n == 0 ? 0.0 : dem.log()[100 * n - 1].t_end + dem.log()[100 * n - 1].inputs[0];
    const double gas_at_start = n == 0 ? 0.0 : gas.log()[n - 1].t_end + gas.log()[n - 1].inputs[0];
    EXPECT_EQ(c.inputs[0], dem_at_start) << n;
    EXPECT_EQ(c.inputs[1], gas_at_start) << n;
    const double force = c.t_end + c.inputs[0] + c.inputs[1];
    for (std::size_t k = 100 * n; k < 100 * (n + 1); ++k) EXPECT_EQ(dem.log()[k].inputs[0], force) << k;
    EXPECT_EQ(gas.log()[n].inputs[0], force) << n;
  }
  EXPECT_NE(sim->schedule().describe().find("coupling [test/node] dt = 0.0001 s (runs at the start of its step)"), std::string::npos)
      << sim->schedule().describe();
}

// A solver that faster solvers read in the same step must run at the start of its interval, one
// that reads a faster solver in the same step at its end: both at once cannot be honoured.
TEST(Scheduler, ConflictingTimingIsRefused) {
  try {
    make(R"(run: {end_time: 1.0e-4}
components:
  fast_in: {type: test/node, dt: 1.0e-6, writes: [x]}
  slow: {type: test/node, dt: 1.0e-4, reads: [x], writes: [y]}
  fast_out: {type: test/node, dt: 1.0e-6, reads: [y], writes: [z]}
)");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("components.slow: cannot honour the timing of its data"), std::string::npos) << m;
    EXPECT_NE(m.find("'y' slow -> fast_out"), std::string::npos) << m;
    EXPECT_NE(m.find("'x' fast_in -> slow"), std::string::npos) << m;
  }
}

TEST(Scheduler, SameStepReadSeesTheWritersNewValue) {
  // dem -> gas same step: at the shared tick the gas runs after the DEM and sees the DEM at
  // the gas step's end time.
  auto sim = make(R"(run: {end_time: 2.0e-4}
components:
  gas: {type: test/node, dt: 1.0e-4, reads: [dem_out], writes: [gas_out]}
  dem: {type: test/node, dt: 1.0e-6, reads: [gas_out], writes: [dem_out], lagged: [gas_out]}
)");
  sim->run();
  EXPECT_EQ(order_names(*sim), (std::vector<std::string>{"dem", "gas"}));
  auto& gas = dynamic_cast<TestNode&>(*sim->find("gas"));
  EXPECT_EQ(gas.log()[0].inputs[0], 100 * 1e-6);
}

TEST(Scheduler, LongRunTimesDoNotDrift) {
  auto sim = make("run: {end_time: 0.05}\ncomponents:\n  dem: {type: test/node, dt: 1.0e-6, writes: [x]}\n");
  sim->run();
  auto& dem = dynamic_cast<TestNode&>(*sim->find("dem"));
  ASSERT_EQ(dem.log().size(), 50000u);
  EXPECT_EQ(dem.log().back().t_end, 50000 * 1e-6);
  EXPECT_DOUBLE_EQ(dem.log().back().t_end, 0.05);
}

TEST(Scheduler, GraphTextAndDot) {
  auto sim = make(R"(run: {end_time: 1.0e-4}
components:
  shaker: {type: motion/shaker, amplitude: 0.001, frequency: 5}
  gas: {type: test/node, dt: 1.0e-4, reads: [dem_out], writes: [gas_out]}
  dem: {type: test/node, dt: 1.0e-6, reads: [gas_out], writes: [dem_out], lagged: [gas_out]}
)");
  const auto text = sim->schedule().describe();
  EXPECT_NE(text.find("1. shaker [motion/shaker] set-up only"), std::string::npos) << text;
  EXPECT_NE(text.find("2. dem [test/node] dt = 1e-06 s, 100x per macro step"), std::string::npos) << text;
  EXPECT_NE(text.find("3. gas [test/node] dt = 0.0001 s, 1x per macro step"), std::string::npos) << text;
  const auto dot = sim->schedule().dot();
  EXPECT_NE(dot.find("\"gas\" -> \"dem\" [label=\"gas_out\", style=dashed]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"dem\" -> \"gas\" [label=\"dem_out\"]"), std::string::npos) << dot;
}

TEST(Scheduler, SaveAndLoadStateRestoresClock) {
  const char* yaml = "run: {end_time: 2.0e-3}\ncomponents:\n  a: {type: test/node, dt: 1.0e-4, writes: [x]}\n";
  auto sim = make(yaml);
  sim->run();
  auto state = sim->save_state();
  auto again = make(yaml, {"run.end_time=4.0e-3"});
  again->load_state(state);
  EXPECT_EQ(again->tick(), sim->tick());
  EXPECT_EQ(again->data().get<double>("x"), sim->data().get<double>("x"));
  again->run();
  auto& a = dynamic_cast<TestNode&>(*again->find("a"));
  ASSERT_EQ(a.log().size(), 20u);
  EXPECT_EQ(a.log().front().t_begin, 20 * 1e-4);
}

}  // namespace
}  // namespace vb
