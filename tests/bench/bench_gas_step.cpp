// Cost of one gas step on the paper's grid (100 x 5 x 80 cells of 2 mm), split into assembly,
// linear solves and coupling, next to the cost of the DEM sub-steps that one gas step hosts
// (100 sub-steps of 1e-6 s, the paper's steps), plus the per-particle cost of deposition and
// interpolation; for 1 and 2 threads in the coupling loops (and the DEM).
//
//   bench_gas_step [particles (200000)] [steps (20)] [scheme: smart|upwind (smart)] [threads (1,2)]
//
// Environment overrides for experiments: GAS_PRESSURE_SOLVER=multigrid|pfmg|eigen (the main
// loop's solver; default multigrid), GAS_SOLVERS (the gas-alone passes, below), GAS_MG_SCALE
// (multigrid coarse-correction scale), GAS_PRECOND=diagonal|ilut|dilu|multigrid (eigen), GAS_PTOL,
// GAS_ILUT_FILL, GAS_ILUT_DROP, GAS_NCORR (pressure correctors), GAS_ALPHA_U (momentum
// relaxation), GAS_MTOL (the momentum linear solves' tolerance), GAS_OUTER_MOMENTUM_TOL and
// GAS_OUTER_MASS_TOL (the step's convergence tolerances), GAS_LOG_ITERATIONS (print residuals),
// GAS_SIMD=auto|scalar|sse2|avx2|avx512 (the momentum rows' width, SolverSettings::simd).
//
// The particles form a packed layer (eps ~ 0.4, floor 0.37) 11 mm thick above z = 17 mm with the
// paper's d = 0.5 mm; U = 0.3 m/s; the fluid step is the paper's 1e-4 s. Each step: void fraction
// (DPVM, 0.5 mm filter), drag coupling with the implicit reaction, one gas step. Prints one line
// per thread count:
//   bench=gas_step threads=... cells=40000 particles=... assemble_s=... solve_s=... other_s=...
//   coupling_s=... per_step_s=... dem_substeps_s=... deposit_ns_per_particle=...
//   interp_ns_per_particle=... force_ns_per_particle=... ... cpu_per_step_s=... gas_pressure_solver=...
//   gas_pfmg_step_ms=... gas_multigrid_step_ms=... (the gas_* keys below)
// dem_substeps_s: the wall time of 100 DEM steps of 1e-6 s for the same number of particles,
// measured on a short run (dem_measured_steps) of a dense packing and scaled: the particles sit on
// a simple cubic lattice of pitch d - 2 um (0.5 mm spheres overlapping by 2 um, six contacts
// each, about a random packing's coordination number) in a 200 x 10 mm box with its walls, the
// shape of the paper's bed. The gas step runs on the same number of threads (solver.threads).
// Times are wall-clock; cpu_per_step_s is the process CPU time of the whole step (deposition,
// coupling, the extra interpolation pass, the gas step), which a loaded machine inflates less.
// coupling_s = void fraction + drag coupling (interpolation, drag law, reaction deposit);
// interp_ns_per_particle is a separate pass that only samples the gas (sample_gas).
// coupling_ns_per_particle = deposit + force, coupling_s per particle (what the coupling component
// runs per gas step: the force pass does its own interpolation). The *_cpu_ns_per_particle keys
// are the same stages in process CPU time (all threads), steadier than wall time on a loaded
// machine. particle_order and interpolation: see COUPLING_ORDER and COUPLING_INTERPOLATION.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/interpolation.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/scene.hpp"
#include "packed_layer.hpp"

using namespace vb::gas;
using Clock = std::chrono::steady_clock;

static double process_cpu_s() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

static double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Wall seconds of 100 DEM steps of 1e-6 s for n particles of a dense packing (see the header).
static double dem_substeps_seconds(std::size_t n, int threads, int measured) {
  const double d = 5e-4, pitch = d - 2e-6;
  const int nx = int(0.2 / pitch), ny = int(0.01 / pitch);
  vb::ParticleSet ps;
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t i = p % std::size_t(nx), j = (p / std::size_t(nx)) % std::size_t(ny),
                      k = p / std::size_t(nx * ny);
    vb::dem::add_sphere(ps, {(double(i) + 0.5) * pitch, (double(j) + 0.5) * pitch, (double(k) + 0.5) * pitch},
                        d / 2, 2500.0);
  }
  vb::dem::DemSettings st;
  st.dt = 1e-6;
  st.domain_lo = {0, 0, 0};
  st.domain_hi = {0.2, 0.01, 0.16};
  st.threads = threads;
  vb::dem::MaterialTable mats;
  mats.add(vb::dem::Material{});  // docs/CASE.md values
  vb::dem::DemSolver dem(st, mats);
  dem.add_wall(vb::dem::Wall({0, 0, 0}, {0, 0, 1}, 0, "floor"));
  vb::dem::add_side_walls(dem, {0, 0, 0}, {nx * pitch, ny * pitch, 0.16});
  dem.set_gravity(vb::dem::constant_gravity({0, 0, -9.81}));
  dem.initialise(ps, 0.0);
  dem.run(5);  // warm-up
  const auto t0 = Clock::now();
  dem.run(measured);
  return since(t0) * 100.0 / measured;
}

// COUPLING_ORDER=cell_sorted: the particles in the order of their gas cells (z slowest) instead of
// random; COUPLING_INTERPOLATION=square_filter: the paper case's 0.5 mm square-filter weights
// instead of trilinear ones.
static bool coupling_order_sorted() {
  const char* e = std::getenv("COUPLING_ORDER");
  return e && std::strcmp(e, "cell_sorted") == 0;
}
static bool coupling_square_filter() {
  const char* e = std::getenv("COUPLING_INTERPOLATION");
  return e && std::strcmp(e, "square_filter") == 0;
}
static void sort_by_cell(std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& h) {
  auto key = [&](const Eigen::Vector3d& p) {
    return std::array<int, 3>{int(p.z() / h.z()), int(p.y() / h.y()), int(p.x() / h.x())};
  };
  std::stable_sort(x.begin(), x.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
}

// ---- The gas step alone, per pressure solver (the gas_* keys). For each solver of GAS_SOLVERS
// (default "pfmg,multigrid"; a list of pfmg, multigrid, eigen) a fresh GasSolver on the same
// particles takes warm-up + `steps` steps, each after the same void fraction and drag coupling
// as the main loop; only the gas step is timed. Keys per solver S:
//   gas_S_step_ms gas_S_assemble_ms gas_S_solve_ms gas_S_pressure_solve_ms gas_S_other_ms   (wall ms per
//                   step; pressure_solve_ms is the pressure-correction share of solve_ms)
//   gas_S_cpu_ms   (process CPU ms per step: all threads; on one thread what a loaded machine
//                   inflates least)
//   gas_S_outer_iterations gas_S_pressure_solves gas_S_pressure_iterations_per_solve
static const char* pressure_solver_name(PressureSolverKind k) {
  return k == PressureSolverKind::pfmg ? "pfmg" : k == PressureSolverKind::multigrid ? "multigrid" : "eigen";
}

static std::string gas_solver_keys(const GasConfig& base, const std::vector<Eigen::Vector3d>& x,
                                   const std::vector<Eigen::Vector3d>& v, const std::vector<double>& r,
                                   int steps, int threads) {
  std::vector<PressureSolverKind> kinds = {PressureSolverKind::pfmg, PressureSolverKind::multigrid};
  if (const char* e = std::getenv("GAS_SOLVERS")) {
    kinds.clear();
    for (const char* k : {"pfmg", "multigrid", "eigen"})
      if (std::strstr(e, k))
        kinds.push_back(std::strcmp(k, "pfmg") == 0        ? PressureSolverKind::pfmg
                        : std::strcmp(k, "multigrid") == 0 ? PressureSolverKind::multigrid
                                                           : PressureSolverKind::eigen);
  }
  std::string out = std::string(" gas_pressure_solver=") + pressure_solver_name(base.solver.pressure_solver.kind);
  for (PressureSolverKind kind : kinds) {
    GasConfig c = base;
    c.solver.threads = threads;
    c.solver.pressure_solver.kind = kind;
    GasSolver gas(c);
    VoidFractionSettings vf;
    vf.threads = threads;
    DragSettings ds;
    ds.threads = threads;
    vb::GridField solid;
    std::vector<Eigen::Vector3d> f(x.size());
    compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
    gas.initialise(0.0);
    DragCoupling coupling(gas.layout());
    const ParticleView pv{x, v, r};
    const int warm = 3;
    double step_s = 0, asm_s = 0, sol_s = 0, psol_s = 0, oth_s = 0, cpu_s = 0;
    long outer = 0, solves = 0, piters = 0;
    double t = 0.0;
    const double dt = 1e-4;
    for (int n = 0; n < warm + steps; ++n, t += dt) {
      compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
      gas.exchange().clear();
      coupling.apply(gas.fields(), c.gas, 0.0, ds, pv, f, &gas.exchange());
      const auto t0 = Clock::now();
      const std::clock_t c0 = std::clock();
      const StepReport rep = gas.step(t, dt);
      const double s = since(t0);
      const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
      if (n < warm) continue;
      step_s += s;
      cpu_s += cpu;
      asm_s += rep.timings.assemble_s;
      sol_s += rep.timings.solve_s;
      psol_s += rep.timings.pressure_solve_s;
      oth_s += rep.timings.other_s;
      outer += rep.iterations;
      solves += rep.pressure_solves;
      piters += rep.pressure_iterations;
    }
    char buf[512];
    const char* k = pressure_solver_name(kind);
    const double ms = 1e3 / steps;
    std::snprintf(buf, sizeof buf,
                  " gas_%s_step_ms=%.2f gas_%s_assemble_ms=%.2f gas_%s_solve_ms=%.2f gas_%s_pressure_solve_ms=%.2f "
                  "gas_%s_other_ms=%.2f "
                  "gas_%s_cpu_ms=%.2f gas_%s_outer_iterations=%.2f gas_%s_pressure_solves=%.2f "
                  "gas_%s_pressure_iterations_per_solve=%.2f",
                  k, step_s * ms, k, asm_s * ms, k, sol_s * ms, k, psol_s * ms, k, oth_s * ms, k, cpu_s * ms, k, double(outer) / steps, k,
                  double(solves) / steps, k, solves ? double(piters) / double(solves) : 0.0);
    out += buf;
  }
  return out;
}

static void run_config(const GasConfig& base, long np, int steps, bool upwind, int threads) {
  GasConfig c = base;
  c.solver.threads = threads;
  GasSolver gas(c);

  const std::size_t n_particles = std::size_t(np);
  PackedLayer layer = packed_layer(n_particles);
  std::vector<Eigen::Vector3d>& x = layer.x;
  const std::vector<Eigen::Vector3d>& v = layer.v;
  const std::vector<double>& r = layer.r;
  std::vector<Eigen::Vector3d> f(n_particles);
  if (coupling_order_sorted()) sort_by_cell(x, c.grid.spacing);

  VoidFractionSettings vf;
  vf.threads = threads;
  DragSettings ds;
  ds.threads = threads;
  ds.interpolation_filter_width = coupling_square_filter() ? 0.5e-3 : 0.0;
  vb::GridField solid;
  compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
  gas.initialise(0.0);
  DragCoupling coupling(gas.layout());
  const ParticleView pv{x, v, r};
  std::vector<GasSample> samples(n_particles);

  const int warm = 3;
  double cpu_dep = 0, cpu_force = 0, cpu_interp = 0;  // process CPU seconds (all threads)
  double t_dep = 0, t_force = 0, t_interp = 0, t_asm = 0, t_sol = 0, t_oth = 0, t_step = 0;
  long iters = 0, piters = 0, miters = 0;
  double t = 0.0;
  const double dt = 1e-4;
  std::clock_t cpu0 = 0;
  for (int n = 0; n < warm + steps; ++n, t += dt) {
    if (n == warm) cpu0 = std::clock();
    auto t0 = Clock::now();
    double c0 = process_cpu_s();
    compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
    const double dep = since(t0), dep_cpu = process_cpu_s() - c0;
    t0 = Clock::now();
    c0 = process_cpu_s();
    gas.exchange().clear();
    coupling.apply(gas.fields(), c.gas, 0.0, ds, pv, f, &gas.exchange());
    const double frc = since(t0), frc_cpu = process_cpu_s() - c0;
    t0 = Clock::now();
    c0 = process_cpu_s();
    sample_gas(gas.grid(), gas.fields(), x, samples, threads);
    const double itp = since(t0), itp_cpu = process_cpu_s() - c0;
    t0 = Clock::now();
    const StepReport rep = gas.step(t, dt);
    const double stp = since(t0);
    if (n < warm) continue;
    t_dep += dep;
    cpu_dep += dep_cpu;
    cpu_force += frc_cpu;
    cpu_interp += itp_cpu;
    t_force += frc;
    t_interp += itp;
    t_asm += rep.timings.assemble_s;
    t_sol += rep.timings.solve_s;
    t_oth += rep.timings.other_s;
    t_step += stp;
    iters += rep.iterations;
    piters += rep.pressure_iterations;
    miters += rep.momentum_iterations;
  }
  const double cpu_per_step = double(std::clock() - cpu0) / CLOCKS_PER_SEC / steps;
  const std::string gas_keys = gas_solver_keys(c, x, v, r, steps, threads);
  const int dem_measured = 20;
  const double dem_s = dem_substeps_seconds(n_particles, threads, dem_measured);
  const double s = steps;
  const double coupling_s = (t_dep + t_force) / s;
  std::printf(
      "bench=gas_step threads=%d cells=%zu particles=%ld steps=%d scheme=%s dt=%.0e assemble_s=%.4e "
      "solve_s=%.4e other_s=%.4e gas_step_s=%.4e coupling_s=%.4e per_step_s=%.4e dem_substeps=100 "
      "dem_dt=1e-06 dem_measured_steps=%d dem_substeps_s=%.4e dem_over_gas_step=%.2f "
      "deposit_ns_per_particle=%.1f interp_ns_per_particle=%.1f force_ns_per_particle=%.1f "
      "outer_iterations=%.2f pressure_krylov_iterations=%.1f momentum_krylov_iterations=%.1f "
      "cpu_per_step_s=%.4e particle_order=%s interpolation=%s coupling_ns_per_particle=%.1f "
      "deposit_cpu_ns_per_particle=%.1f interp_cpu_ns_per_particle=%.1f force_cpu_ns_per_particle=%.1f%s\n",
      threads, gas.grid().cells().owned_count(), np, steps, upwind ? "upwind" : "smart", dt, t_asm / s,
      t_sol / s, t_oth / s, t_step / s, coupling_s, t_step / s + coupling_s, dem_measured, dem_s,
      dem_s / (t_step / s + coupling_s), 1e9 * t_dep / s / double(np), 1e9 * t_interp / s / double(np),
      1e9 * t_force / s / double(np), iters / s, piters / s, miters / s, cpu_per_step,
      coupling_order_sorted() ? "cell_sorted" : "random", coupling_square_filter() ? "square_filter" : "trilinear",
      1e9 * (t_dep + t_force) / s / double(np), 1e9 * cpu_dep / s / double(np), 1e9 * cpu_interp / s / double(np),
      1e9 * cpu_force / s / double(np), gas_keys.c_str());
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  const long np = argc > 1 ? std::atol(argv[1]) : 200000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
  const bool upwind = argc > 3 && std::strcmp(argv[3], "upwind") == 0;
  std::vector<int> thread_counts = {1, 2};
  if (argc > 4) thread_counts = {std::atoi(argv[4])};

  GasConfig c;
  c.grid.cells = {100, 5, 80};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
  c.solver.convection = upwind ? ConvectionScheme::upwind : ConvectionScheme::smart;
  if (const char* e = std::getenv("GAS_PRECOND"))
    c.solver.pressure_solver.eigen.preconditioner =
        std::strcmp(e, "diagonal") == 0    ? Preconditioner::diagonal
        : std::strcmp(e, "dilu") == 0      ? Preconditioner::dilu
        : std::strcmp(e, "multigrid") == 0 ? Preconditioner::multigrid
                                           : Preconditioner::ilut;
  c.solver.log_iterations = std::getenv("GAS_LOG_ITERATIONS") != nullptr;
  if (const char* e = std::getenv("GAS_NCORR")) c.solver.pressure_correctors = std::atoi(e);
  if (const char* e = std::getenv("GAS_SIMD")) c.solver.simd = e;
  if (const char* e = std::getenv("GAS_ALPHA_U")) c.solver.momentum_relaxation = std::atof(e);
  if (const char* e = std::getenv("GAS_PTOL")) c.solver.pressure_solver.tolerance = std::atof(e);
  if (const char* e = std::getenv("GAS_MTOL")) c.solver.momentum_solver.tolerance = std::atof(e);
  if (const char* e = std::getenv("GAS_OUTER_MOMENTUM_TOL")) c.solver.momentum_tolerance = std::atof(e);
  if (const char* e = std::getenv("GAS_OUTER_MASS_TOL")) c.solver.mass_tolerance = std::atof(e);
  if (const char* e = std::getenv("GAS_MG_SCALE"))
    c.solver.pressure_solver.multigrid_correction_scale = std::atof(e);
  if (const char* e = std::getenv("GAS_PRESSURE_SOLVER"))
    c.solver.pressure_solver.kind = std::strcmp(e, "multigrid") == 0 ? PressureSolverKind::multigrid
                                    : std::strcmp(e, "eigen") == 0   ? PressureSolverKind::eigen
                                                                     : PressureSolverKind::pfmg;
  if (const char* e = std::getenv("GAS_ILUT_FILL"))
    c.solver.pressure_solver.eigen.ilut_fill_factor = std::atoi(e);
  if (const char* e = std::getenv("GAS_ILUT_DROP"))
    c.solver.pressure_solver.eigen.ilut_drop_tolerance = std::atof(e);
  for (int threads : thread_counts) run_config(c, np, steps, upwind, threads);
  return 0;
}
