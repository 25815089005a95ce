// DEM throughput in beds that move (issue 15), where the neighbour search has to follow the
// particles; bench_dem_peer's settled bed rebuilds its lists rarely. Two scenes, one
// machine-readable line per scene and thread count:
//
//  - dem_shaken: the peer packing (pipelines/dem/packings/peer_scene.h5, 21,193 beads in a 20 x 10
//    mm box, docs/CASE.md "The DEM throughput scene") on a floor shaken at 20 Hz, 1.5 mm (Gamma =
//    A (2 pi f)^2 / g = 2.41: the bed leaves the floor every cycle and lands on it again), dt =
//    5e-6 s, 0.2 s (40,000 steps, four cycles) from rest, DEM only.
//  - dem_bubbling: a coupled CFD-DEM bed at the paper's 10 mm depth: a 40 x 10 mm column 60 mm
//    high on the paper's 2 mm gas grid, the paper's beads (d = 0.5 +- 0.03 mm, 0.4-0.6 mm)
//    generated on a loose lattice to fill 15 mm at a solid fraction of 0.6 (about 55,000 beads),
//    poured for 0.06 s without gas, then fluidized at U = 0.35 m/s (about 1.4 Umf) for 0.05 s;
//    from that state (prepared once, on the largest thread count listed) each thread count runs
//    0.02 s (2,000 DEM steps of 1e-5 s, 20 gas steps of 1e-4 s). The column (39 mm fill,
//    140,000 beads) is BUBBLING_FILL=0.039, several times longer. Coupling as the pipeline's (explicit:
//    the fluid force from the last gas field, held over the ten DEM sub-steps; Gidaspow drag; the
//    void fraction by divided particle volume with the 0.5 mm filter).
//
//   bench_dem_moving [shaken|bubbling|all (all)] [thread counts, comma separated (1,2)]
// Environment overrides for experiments: DEM_SKIN (m: a fixed skin; unset, the solver chooses it,
// kernels/skin_choice.hpp, and skin= prints the last one), DEM_SORT (rebuilds between sorts),
// DEM_SIMD, SHAKEN_TIME (s of shaking, 0.2), BUBBLING_FILL (m of settled bed, 0.015),
// BUBBLING_TIME (s timed, 0.02), BUBBLING_FLUIDIZE (s of fluidization before timing, 0.05).
//
// particle_steps_per_s: free particle-steps per wall second of the DEM's own stepping (for the
// bubbling bed: the DEM sub-steps only; gas_s and coupling_s are the rest of its wall time).
// neighbour_share = neighbour_s / dem_s, the fraction of the DEM's wall time spent deciding on
// and rebuilding the neighbour lists; contacts_s, neighbour_s, integrate_s and walls_s are the
// DEM's own phase timers (DemTimings); rebuilds counts the lists' builds in the timed part and
// steps_per_rebuild is the mean interval between them. nbr_*_s split neighbour_s: the test at
// every step (check), the spatial sorts, and the rebuilds' phases (NeighbourList's RebuildTimings).
// for_pairs, for_walls, for_prescribed: which test of the rebuild decision fired (DemStats).
#include <omp.h>
#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/scene.hpp"
#include "components/particles/packing/generate.hpp"
#include "components/particles/packing/packing_file.hpp"

using namespace vb;
using namespace vb::dem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double env_or(const char* name, double fallback) {
  const char* s = std::getenv(name);
  return s ? std::stod(s) : fallback;
}

// CPU seconds of the whole process (all threads), as bench_dem_peer.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_stime.tv_usec);
}

void apply_env(DemSettings& s) {
  if (const char* v = std::getenv("DEM_SKIN")) s.skin = std::stod(v);
  if (const char* v = std::getenv("DEM_SORT")) s.sort_interval = std::stoi(v);
  if (const char* v = std::getenv("DEM_SIMD")) s.simd = v;
}

Material glass() {  // docs/CASE.md: the reference case's values
  Material m;
  m.density = 2500.0;
  m.young = 1e6;
  m.poisson = 0.22;
  m.restitution_normal = 0.9;
  m.restitution_tangential = 0.9;
  m.friction = 0.35;
  return m;
}

struct Measured {
  std::size_t particles = 0;
  std::int64_t steps = 0, rebuilds = 0;
  double dem_s = 0.0, cpu_s = 0.0, gas_s = 0.0, coupling_s = 0.0;
  DemTimings tm;
  DemStats stats, stats0;  // at the end and the start of the timed part
  double skin = 0.0;
  std::string simd;
};

void print(const char* scene, int threads, const Measured& m, const std::string& extra) {
  const double ps = double(m.particles) * double(m.steps);
  std::printf(
      "bench=%s threads=%d particles=%zu steps=%lld particle_steps_per_s=%.4g neighbour_share=%.3f dem_s=%.3f "
      "contacts_s=%.3f neighbour_s=%.3f integrate_s=%.3f walls_s=%.3f rebuilds=%lld steps_per_rebuild=%.1f "
      "skin=%.3g pair_candidates=%zu pair_contacts=%zu wall_contacts=%zu cpu_s=%.3f simd=%s nbr_check_s=%.3f "
      "nbr_sort_s=%.3f nbr_histories_s=%.3f nbr_binning_s=%.3f nbr_pairs_s=%.3f nbr_walls_s=%.3f "
      "nbr_carry_s=%.3f for_pairs=%lld for_walls=%lld for_prescribed=%lld%s\n",
      scene, threads, m.particles, (long long)m.steps, ps / m.dem_s, m.tm.neighbour / m.dem_s, m.dem_s,
      m.tm.contacts, m.tm.neighbour, m.tm.integrate, m.tm.walls, (long long)m.rebuilds,
      m.rebuilds > 0 ? double(m.steps) / double(m.rebuilds) : double(m.steps), m.skin, m.stats.pair_candidates,
      m.stats.pair_contacts, m.stats.wall_contacts, m.cpu_s, m.simd.c_str(), m.tm.neighbour_check,
      m.tm.neighbour_sort, m.tm.rebuild.histories, m.tm.rebuild.binning, m.tm.rebuild.pairs, m.tm.rebuild.walls,
      m.tm.rebuild.carry, (long long)(m.stats.rebuilds_for_pairs - m.stats0.rebuilds_for_pairs),
      (long long)(m.stats.rebuilds_for_walls - m.stats0.rebuilds_for_walls),
      (long long)(m.stats.rebuilds_for_prescribed - m.stats0.rebuilds_for_prescribed), extra.c_str());
  std::fflush(stdout);
}

// ---- the shaken peer packing --------------------------------------------------------------

ParticleSet load_peer_scene(double density) {
  const Packing p = vb::read_packing(VIBROBED_SOURCE_DIR "/pipelines/dem/packings/peer_scene.h5");
  ParticleSet ps;
  for (std::size_t i = 0; i < p.size(); ++i) add_sphere(ps, p.position[i], 0.5 * p.diameter[i], density);
  return ps;
}

void shaken(int threads) {
  const Material m = glass();
  static const ParticleSet packing = load_peer_scene(m.density);
  const double dt = 5e-6, duration = env_or("SHAKEN_TIME", 0.2);
  MaterialTable mats;
  mats.add(m);
  DemSettings set;
  set.dt = dt;
  set.domain_lo = {0.0, 0.0, -0.005};
  set.domain_hi = {0.02, 0.01, 0.04};
  set.threads = threads;
  apply_env(set);
  DemSolver dem(set, std::move(mats));
  auto shaker = std::make_shared<SinusoidalLaw>(0.0015, 20.0, 0.0);  // Gamma = 2.41
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor").moving(shaker, {0, 0, 1}));
  dem.add_wall(Wall({0, 0, 0.04}, {0, 0, -1}, 0, "top"));
  add_side_walls(dem, {0, 0, 0}, {0.02, 0.01, 0.04});
  dem.set_gravity(constant_gravity({0, 0, -9.81}));
  dem.initialise(packing, 0.0);
  dem.reset_timings();
  Measured r;
  r.particles = packing.n_owned;
  r.steps = std::llround(duration / dt);
  const DemStats s0 = dem.stats();
  const std::int64_t rb0 = s0.rebuilds;
  const double cpu0 = cpu_seconds();
  const Clock::time_point t0 = Clock::now();
  dem.run(r.steps);
  r.dem_s = since(t0);
  r.cpu_s = cpu_seconds() - cpu0;
  r.tm = dem.timings();
  r.stats = dem.stats();
  r.stats0 = s0;
  r.rebuilds = r.stats.rebuilds - rb0;
  r.skin = dem.skin();
  r.simd = dem.simd_isa();
  // The bed's top at the end (highest centre), to show it was thrown about.
  ParticleSet out = packing;
  dem.copy_to(out);
  double top = 0.0;
  for (const auto& x : out.position) top = std::max(top, x.z());
  char extra[96];
  std::snprintf(extra, sizeof extra, " gamma=2.41 dt=%.3g top_z=%.4f outside=%zu", dt, top, dem.count_outside_domain());
  print("dem_shaken", threads, r, extra);
}

// ---- the bubbling bed ---------------------------------------------------------------------

constexpr double kLx = 0.04, kLy = 0.01, kCell = 2e-3;
double fill_height() { return env_or("BUBBLING_FILL", 0.015); }
// Four fills: room for the generated lattice (2.1 fills) and for the bubbling bed's splashes.
double column_height() { return kCell * std::ceil(4.0 * fill_height() / kCell - 1e-9); }
constexpr double kU = 0.35;               // m/s, about 1.4 Umf
constexpr double kDemDt = 1e-5, kGasDt = 1e-4;
constexpr int kSubsteps = 10;

gas::GasConfig column_gas(double u) {
  gas::GasConfig c;
  c.grid.cells = {int(std::lround(kLx / kCell)), int(std::lround(kLy / kCell)),
                  int(std::lround(column_height() / kCell))};
  c.grid.spacing = Eigen::Vector3d(kCell, kCell, kCell);
  c.boundaries.inlet_superficial_velocity = [u](double) { return u; };
  return c;
}

std::unique_ptr<DemSolver> column_dem(int threads, const Material& m = glass(), double dt = kDemDt) {
  MaterialTable mats;
  mats.add(m);
  DemSettings set;
  set.dt = dt;
  set.allow_large_dt = dt > kDemDt;
  set.domain_lo = {0, 0, 0};
  const double lz = column_height();
  set.domain_hi = {kLx, kLy, lz};
  set.threads = threads;
  apply_env(set);
  auto dem = std::make_unique<DemSolver>(set, std::move(mats));
  dem->add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "distributor"));
  dem->add_wall(Wall({0, 0, lz}, {0, 0, -1}, 0, "lid"));
  add_side_walls(*dem, {0, 0, 0}, {kLx, kLy, lz});
  dem->set_gravity(constant_gravity({0, 0, -9.81}));
  return dem;
}

// The coupled bed: gas, coupling and DEM stepped as the pipeline steps them (see the header).
struct Column {
  gas::GasSolver gas;
  std::unique_ptr<DemSolver> dem;
  ParticleSet ps;
  gas::VoidFractionSettings vf;
  gas::DragSettings drag;
  gas::DragCoupling coupling;
  gas::DragAccumulator acc;
  GridField solid_work;
  std::vector<Eigen::Vector3d> force;
  double t = 0.0, gas_s = 0.0, coupling_s = 0.0, dem_s = 0.0;

  Column(const ParticleSet& bed, double t0, int threads)
      : gas(column_gas(kU)), dem(column_dem(threads)), ps(bed), coupling(gas.layout()), acc(gas.grid()), t(t0) {
    vf.threads = threads;
    drag.threads = threads;
    gas::compute_void_fraction(gas.layout(), vf, std::span(ps.position.data(), ps.n_owned),
                               std::span(ps.radius.data(), ps.n_owned), solid_work, gas.void_fraction());
    gas.initialise(t0);
    dem->initialise(ps, t0);
    force.assign(ps.n_owned, Eigen::Vector3d::Zero());
  }
  void gas_step() {
    Clock::time_point c = Clock::now();
    acc.reset();
    acc.add_substep(coupling, gas.fields(), gas.config().gas, 0.0, drag, gas::owned_particles(ps), force, kGasDt);
    dem->set_external_forces(force);
    coupling_s += since(c);
    c = Clock::now();
    dem->run(kSubsteps);
    dem_s += since(c);
    c = Clock::now();
    dem->copy_to(ps);
    gas::compute_void_fraction(gas.layout(), vf, std::span(ps.position.data(), ps.n_owned),
                               std::span(ps.radius.data(), ps.n_owned), solid_work, gas.void_fraction());
    acc.average_into(gas.exchange());
    coupling_s += since(c);
    c = Clock::now();
    gas.step(t, kGasDt);
    gas_s += since(c);
    t += kGasDt;
  }
};

// Generated, settled without gas, then fluidized: the bed the timed runs start from.
ParticleSet bubbling_bed(int threads, double* t_end) {
  const Material m = glass();
  GenerateRequest req;
  req.lo = {0, 0, 0};
  req.hi = {kLx, kLy, fill_height()};
  req.size = {0.5e-3, 0.03e-3, 0.4e-3, 0.6e-3};  // docs/CASE.md phase 1
  req.packing_fraction = 0.6;
  req.seed = 15;
  const Packing pk = generate_loose_packing(req);
  ParticleSet ps;
  for (std::size_t i = 0; i < pk.size(); ++i) add_sphere(ps, pk.position[i], 0.5 * pk.diameter[i], m.density);
  {
    // The lattice (solid fraction 0.29) falls and packs in 0.06 s; poured as test_minimum_fluidization
    // pours (frictionless, e = 0.3, steps of 2e-5 s) to settle in fewer steps.
    Material pour = m;
    pour.restitution_normal = pour.restitution_tangential = 0.3;
    pour.friction = 0.0;
    auto dem = column_dem(threads, pour, 2e-5);
    dem->initialise(ps, 0.0);
    dem->run(3000);
    dem->copy_to(ps);
    for (auto& v : ps.velocity) v.setZero();
    for (auto& w : ps.angular_velocity) w.setZero();
  }
  Column col(ps, 0.06, threads);
  const long fluidize = std::lround(env_or("BUBBLING_FLUIDIZE", 0.05) / kGasDt);
  for (long n = 0; n < fluidize; ++n) col.gas_step();
  *t_end = col.t;
  return col.ps;
}

void bubbling(const std::vector<int>& thread_counts) {
  int most = 1;
  for (int t : thread_counts) most = std::max(most, t);
  double t0 = 0.0;
  const Clock::time_point p0 = Clock::now();
  const ParticleSet bed = bubbling_bed(most, &t0);
  const double prepare_s = since(p0);
  const long gas_steps = std::lround(env_or("BUBBLING_TIME", 0.02) / kGasDt);
  for (int threads : thread_counts) {
    omp_set_num_threads(threads);
    Column col(bed, t0, threads);
    col.dem->reset_timings();
    const DemStats s0 = col.dem->stats();
    const std::int64_t rb0 = s0.rebuilds;
    const double cpu0 = cpu_seconds();
    for (long n = 0; n < gas_steps; ++n) col.gas_step();
    Measured r;
    r.particles = bed.n_owned;
    r.steps = gas_steps * kSubsteps;
    r.dem_s = col.dem_s;
    r.cpu_s = cpu_seconds() - cpu0;
    r.tm = col.dem->timings();
    r.stats = col.dem->stats();
    r.stats0 = s0;
    r.rebuilds = r.stats.rebuilds - rb0;
    r.skin = col.dem->skin();
    r.simd = col.dem->simd_isa();
    // How much the bed moves: the mean particle speed and the highest centre at the end.
    double speed = 0.0, top = 0.0;
    for (std::size_t i = 0; i < col.ps.n_owned; ++i) {
      speed += col.ps.velocity[i].norm();
      top = std::max(top, col.ps.position[i].z());
    }
    char extra[192];
    std::snprintf(extra, sizeof extra, " U=%.2f gas_s=%.3f coupling_s=%.3f t_start=%.3f mean_speed=%.4f top_z=%.4f prepare_s=%.1f",
                  kU, col.gas_s, col.coupling_s, t0, speed / double(col.ps.n_owned), top, prepare_s);
    print("dem_bubbling", threads, r, extra);
  }
}

int bench_main(int argc, char** argv) {
  const std::string scene = argc > 1 ? argv[1] : "all";
  const std::string thread_list = argc > 2 ? argv[2] : "1,2";
  if (scene != "all" && scene != "shaken" && scene != "bubbling")
    throw std::runtime_error("unknown scene '" + scene + "' (shaken, bubbling or all)");
  spdlog::set_level(spdlog::level::err);  // the pour's dt warning is intended
  std::vector<int> threads;
  std::stringstream tl(thread_list);
  for (std::string item; std::getline(tl, item, ',');) threads.push_back(std::stoi(item));
  if (scene != "bubbling")
    for (int t : threads) {
      omp_set_num_threads(t);
      shaken(t);
    }
  if (scene != "shaken") bubbling(threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return bench_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_moving: %s\n", e.what());
    return 2;
  }
}
