// The gas step over ranks (issue 13): one gas step on the paper's grid (100 x 5 x 80 cells of
// 2 mm) with the gas whole on one process (solver.decomposition: none) and split into z-slabs
// (z_slabs), x-slabs (x_slabs) or boxes along x and z (boxes: the chosen grid, or
// GAS_RANK_GRID=columns,rows), on as many ranks as the launcher starts.
//
//   bench_gas_ranks [steps (10)] [decompositions (none,z_slabs; or x_slabs, boxes)]
//   mpirun -np 2 bench_gas_ranks 10 z_slabs
//   GAS_RANK_GRID=2,2 mpirun -np 4 bench_gas_ranks 10 boxes
//   GAS_MOMENTUM=hypre bench_gas_ranks 10 z_slabs     (the momentum by hypre's Struct BiCGSTAB)
//
// The scene is bench_gas_step's: 200,000 beads of 0.5 mm in a packed layer 11 mm thick above
// z = 17 mm (the same random positions on every rank), U = 0.3 m/s, the paper's gas step of
// 1e-4 s, the void fraction and the implicit drag reaction of the beads at rest computed again
// before every step (untimed: every rank computes them whole here). Both use hypre's PFMG for the
// pressure, so the two lines differ only in the decomposition. Prints one line per decomposition:
//   bench=gas_ranks ranks=... decomposition=... cells=40000 steps=... step_ms=... assemble_ms=...
//   solve_ms=... other_ms=... whole_ms=... outer_iterations=... momentum_iterations=... pressure_iterations=...
// step_ms is the slowest rank's wall time per step; the stage times are rank 0's. whole_ms (part of
// other_ms, StepTimings::whole_s) is what each rank does on the whole grid whatever its share.
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "framework/parallel/ranks.hpp"
#include "packed_layer.hpp"

using namespace vb::gas;
using Clock = std::chrono::steady_clock;

static GasConfig paper_grid(GasDecomposition d) {
  GasConfig c;
  c.grid.origin = {0, 0, 0};
  c.grid.cells = {100, 5, 80};
  c.grid.spacing = {2e-3, 2e-3, 2e-3};
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.solver.convection = ConvectionScheme::smart;
  c.solver.pressure_solver.kind = PressureSolverKind::pfmg;
  c.solver.decomposition = d;
  // GAS_MOMENTUM=hypre: the momentum systems by hypre's Struct BiCGSTAB instead of ours.
  if (const char* h = std::getenv("GAS_MOMENTUM"); h != nullptr && std::string(h) == "hypre")
    c.solver.momentum_solver.kind = MomentumSolverKind::hypre_bicgstab;
  if (const char* g = std::getenv("GAS_RANK_GRID"); g != nullptr && d == GasDecomposition::boxes)
    std::sscanf(g, "%d,%d", &c.solver.rank_grid[0], &c.solver.rank_grid[1]);
  c.solver.dt_max = 1e-4;
  return c;
}

static void run(GasDecomposition d, int steps) {
  GasConfig c = paper_grid(d);
  GasSolver gas(c);
  const PackedLayer layer = packed_layer(200000);
  const auto& x = layer.x;
  const auto& v = layer.v;
  const auto& r = layer.r;
  std::vector<Eigen::Vector3d> f(x.size());
  VoidFractionSettings vf;
  DragSettings ds;
  vb::GridField solid;
  compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
  gas.initialise(0.0);
  DragCoupling coupling(gas.layout());
  const ParticleView pv{x, v, r};
  const int warm = 2;
  double t = 0.0, wall = 0.0, asm_s = 0.0, sol_s = 0.0, oth_s = 0.0, whole_s = 0.0;
  long outer = 0, miters = 0, piters = 0;
  const double dt = 1e-4;
  for (int s = 0; s < warm + steps; ++s, t += dt) {
    compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
    gas.exchange().clear();
    coupling.apply(gas.fields(), c.gas, 0.0, ds, pv, f, &gas.exchange());
    if (vb::parallel::active()) MPI_Barrier(vb::parallel::comm());
    const auto t0 = Clock::now();
    const StepReport rep = gas.step(t, dt);
    const double w = std::chrono::duration<double>(Clock::now() - t0).count();
    if (s < warm) continue;
    wall += w;
    asm_s += rep.timings.assemble_s;
    sol_s += rep.timings.solve_s;
    oth_s += rep.timings.other_s;
    whole_s += rep.timings.whole_s;
    outer += rep.iterations;
    miters += rep.momentum_iterations;
    piters += rep.pressure_iterations;
  }
  double slowest = wall;
  if (vb::parallel::active()) MPI_Allreduce(&wall, &slowest, 1, MPI_DOUBLE, MPI_MAX, vb::parallel::comm());
  if (!vb::parallel::is_root()) return;
  const double ms = 1e3 / steps;
  std::printf(
      "bench=gas_ranks ranks=%d decomposition=%s momentum=%s cells=%zu steps=%d step_ms=%.2f assemble_ms=%.2f solve_ms=%.2f "
      "other_ms=%.2f whole_ms=%.2f outer_iterations=%.2f momentum_iterations=%.1f pressure_iterations=%.1f\n",
      vb::parallel::size(),
      d == GasDecomposition::z_slabs   ? "z_slabs"
      : d == GasDecomposition::x_slabs ? "x_slabs"
      : d == GasDecomposition::boxes   ? "boxes"
                                       : "none",
      c.solver.momentum_solver.kind == MomentumSolverKind::hypre_bicgstab ? "hypre" : "jacobi_bicgstab",
      gas.grid().cells().owned_count(),
      steps, slowest * ms, asm_s * ms, sol_s * ms, oth_s * ms, whole_s * ms, double(outer) / steps, double(miters) / steps,
      double(piters) / steps);
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  vb::parallel::init_if_launched(&argc, &argv);
  const int steps = argc > 1 ? std::atoi(argv[1]) : 10;
  std::string which = argc > 2 ? argv[2] : "none,z_slabs";
  std::stringstream list(which);
  for (std::string d; std::getline(list, d, ',');) {
    if (d == "none" && vb::parallel::size() > 1) continue;  // the whole gas on every rank: one rank's time
    run(d == "z_slabs"   ? GasDecomposition::z_slabs
        : d == "x_slabs" ? GasDecomposition::x_slabs
        : d == "boxes"   ? GasDecomposition::boxes
                         : GasDecomposition::none,
        steps);
  }
  vb::parallel::finalize();
  return 0;
}
