// The gas's SIMD row kernels (components/gas/row_kernels.hpp: the momentum rows, the SMART face
// pass, the pressure-correction rows) against the scalar loops, which are the reference: every
// width must give the same bits. The scenes cover
// what the row patterns encode: no-slip and free-slip walls (images that fold into the diagonal
// or read a fixed value), a moving wall (Method 4's sliding walls: the wall-velocity terms),
// periodic axes (wrapped columns), the inlet and the outlet (its pressure faces), beads that move (a drag coefficient and
// source on the right-hand side), the upwind and SMART schemes, and one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/gas/row_kernels.hpp"
#include "framework/core/errors.hpp"

using namespace vb::gas;

namespace {

struct Scene {
  SideWall x = SideWall::no_slip, y = SideWall::no_slip;
  ConvectionScheme scheme = ConvectionScheme::smart;
  bool moving_wall = false;
  int threads = 1;
};

// The fields after five coupled steps with the momentum rows through `simd`.
std::vector<double> run(const Scene& sc, const std::string& simd) {
  GasConfig c;
  c.grid.cells = {19, 5, 12};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.x_walls = sc.x;
  c.boundaries.y_walls = sc.y;
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  if (sc.moving_wall) c.boundaries.wall_velocity_z = [](double t) { return 0.05 * std::sin(2e3 * t); };
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
  c.solver.convection = sc.scheme;
  c.solver.threads = sc.threads;
  c.solver.simd = simd;
  GasSolver s(c);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
  for (int p = 0; p < 6000; ++p) {  // a packed layer in the lower half, the beads moving
    x.emplace_back(38e-3 * u(rng), 10e-3 * u(rng), 2e-3 + 10e-3 * u(rng));
    v.emplace_back(0.02 * (u(rng) - 0.5), 0.02 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5));
    r.push_back(2.5e-4);
  }
  VoidFractionSettings vf;
  vb::GridField solid;
  compute_void_fraction(s.layout(), vf, x, r, solid, s.void_fraction());
  s.initialise(0.0);
  DragCoupling coupling(s.layout());
  std::vector<Eigen::Vector3d> force(x.size());
  for (int n = 0; n < 5; ++n) {
    s.exchange().clear();
    coupling.apply(s.fields(), c.gas, 0.0, DragSettings{}, ParticleView{x, v, r}, force, &s.exchange());
    const StepReport rep = s.step(n * 1e-4, 1e-4);
    EXPECT_TRUE(rep.converged);
  }
  std::vector<double> out = s.fields().pressure.values;
  for (int a = 0; a < 3; ++a)
    out.insert(out.end(), s.fields().velocity[a].values.begin(), s.fields().velocity[a].values.end());
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::vector<std::string> widths() {
  std::vector<std::string> w;
  for (const char* k : {"sse2", "avx2", "avx512"}) {
    try {
      gas_row_kernels(k);
      w.emplace_back(k);
    } catch (const vb::ConfigError&) {  // not on this CPU
    }
  }
  return w;
}

}  // namespace

TEST(GasRowKernels, EveryWidthIsTheScalarLoopBitwise) {
  const std::vector<Scene> scenes = {
      {},                                                                              // the paper's walls
      {SideWall::free_slip, SideWall::no_slip, ConvectionScheme::smart, false, 1},     // free-slip images
      {SideWall::no_slip, SideWall::no_slip, ConvectionScheme::smart, true, 1},        // sliding walls
      {SideWall::periodic, SideWall::no_slip, ConvectionScheme::smart, false, 1},      // wrapped x
      {SideWall::no_slip, SideWall::periodic, ConvectionScheme::upwind, false, 1},     // wrapped y, upwind
      {SideWall::no_slip, SideWall::no_slip, ConvectionScheme::van_leer, true, 2},     // two threads
  };
  const std::vector<std::string> w = widths();
  ASSERT_FALSE(w.empty());
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const std::vector<double> ref = run(scenes[k], "scalar");
    for (const std::string& simd : w) EXPECT_TRUE(same_bits(run(scenes[k], simd), ref)) << "scene " << k << ", " << simd;
  }
}

TEST(GasRowKernels, UnknownOrUnsupportedWidthIsAConfigError) {
  EXPECT_THROW(gas_row_kernels("avx1024"), vb::ConfigError);
  EXPECT_EQ(std::string(gas_row_kernels("scalar").name), "scalar");
  EXPECT_EQ(gas_row_kernels("scalar").run, nullptr);
}
