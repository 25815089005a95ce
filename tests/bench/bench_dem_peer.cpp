// DEM throughput on the peer scene (docs/CASE.md, "The DEM throughput scene"): 21,193 glass beads in a
// 20 x 10 mm box with a floor vibrating at 4.5 mm, 5 Hz; dt = 1e-6 s; 5000 timed steps after a
// short warm-up, for 1 and 2 threads. Prints one machine-readable line per thread count.
//
//   bench_dem_peer [packing (.h5 or .csv)] [steps] [thread counts, comma separated]
//   mpirun -n N bench_dem_peer ...   one run over N ranks (issue 13; threads per rank default 1);
//                                    rank 0 prints the line, with ranks=N and the slowest rank's wall
//                                    time, and the pair counts summed over ranks
// Environment overrides for experiments: DEM_SKIN (m), DEM_SORT (rebuilds between sorts),
// DEM_SIMD (auto|sse2|avx2|avx512), DEM_WARMUP (steps, default 200).
// particle_steps_per_s is the figure to report (wall clock of the stepping loop); cpu_s and
// particle_steps_per_cpu_s are added because wall time on a shared machine also counts waiting.
#include <omp.h>
#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/packing/packing_file.hpp"
#include "framework/parallel/ranks.hpp"

using namespace vb;
using namespace vb::dem;

namespace {

// CPU seconds of the whole process (all threads): robust to a shared, loaded machine where wall
// time also counts the time this process waited for a core.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_stime.tv_usec);
}

// The scene's packing (CSV or HDF5, through the same reader as the pipelines), as free particles.
ParticleSet load_scene(const std::string& path, double density) {
  const Packing p = vb::read_packing(path);
  ParticleSet ps;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = 0.5 * p.diameter[i];
    ps.position.push_back(p.position[i]);
    ps.radius.push_back(r);
    ps.mass.push_back(density * 4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  const std::size_t n = ps.position.size();
  ps.n_owned = n;
  ps.velocity.assign(n, Eigen::Vector3d::Zero());
  ps.angular_velocity.assign(n, Eigen::Vector3d::Zero());
  ps.force.assign(n, Eigen::Vector3d::Zero());
  ps.torque.assign(n, Eigen::Vector3d::Zero());
  ps.kind.assign(n, std::uint8_t(ParticleKind::free));
  ps.material.assign(n, 0);
  ps.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) ps.id[i] = i;
  return ps;
}

}  // namespace

int bench_main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : VIBROBED_SOURCE_DIR "/pipelines/dem/packings/peer_scene.h5";
  const long steps = argc > 2 ? std::stol(argv[2]) : 5000;
  const int ranks = parallel::size();
  std::string thread_list = argc > 3 ? argv[3] : ranks > 1 ? "1" : "1,2";
  const long warmup = std::getenv("DEM_WARMUP") ? std::stol(std::getenv("DEM_WARMUP")) : 200;
  spdlog::set_level(spdlog::level::warn);

  Material glass;  // the reference case's values
  glass.density = 2500.0;
  glass.young = 1e6;
  glass.poisson = 0.22;
  glass.restitution_normal = 0.9;
  glass.restitution_tangential = 0.9;
  glass.friction = 0.35;
  const ParticleSet packing = load_scene(path, glass.density);

  std::stringstream tl(thread_list);
  std::string item;
  while (std::getline(tl, item, ',')) {
    const int threads = std::stoi(item);
    omp_set_num_threads(threads);
    MaterialTable mats;
    mats.add(glass);
    DemSettings set;
    set.dt = 1e-6;
    set.domain_lo = {0.0, 0.0, -0.005};
    set.domain_hi = {0.02, 0.01, 0.04};
    if (const char* s = std::getenv("DEM_SKIN")) set.skin = std::stod(s);
    if (const char* s = std::getenv("DEM_SORT")) set.sort_interval = std::stoi(s);
    if (const char* s = std::getenv("DEM_SIMD")) set.simd = s;
    DemSolver dem(set, std::move(mats));
    auto shaker = std::make_shared<SinusoidalLaw>(0.0045, 5.0, 0.0);
    dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor").moving(shaker, {0, 0, 1}));
    dem.add_wall(Wall({0, 0, 0.04}, {0, 0, -1}, 0, "top"));
    dem.add_wall(Wall({0, 0, 0}, {1, 0, 0}, 0, "x-"));
    dem.add_wall(Wall({0.02, 0, 0}, {-1, 0, 0}, 0, "x+"));
    dem.add_wall(Wall({0, 0, 0}, {0, 1, 0}, 0, "y-"));
    dem.add_wall(Wall({0, 0.01, 0}, {0, -1, 0}, 0, "y+"));
    dem.set_gravity(constant_gravity({0, 0, -9.81}));
    dem.initialise(packing, 0.0);
    dem.run(warmup);
    dem.reset_timings();
    const DemStats s0 = dem.stats();
    if (ranks > 1) MPI_Barrier(parallel::comm());
    const double cpu0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    dem.run(steps);
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double cpu = cpu_seconds() - cpu0;
    DemStats s1 = dem.stats();
    const std::size_t outside = dem.count_outside_domain();
    if (ranks > 1) {
      // The slowest rank's wall time and all ranks' CPU time; the last list's pairs of all ranks
      // (each rank's candidates are those of the rows of the particles it owns).
      MPI_Allreduce(MPI_IN_PLACE, &wall, 1, MPI_DOUBLE, MPI_MAX, parallel::comm());
      MPI_Allreduce(MPI_IN_PLACE, &cpu, 1, MPI_DOUBLE, MPI_SUM, parallel::comm());
      unsigned long long c[2] = {s1.pair_contacts, s1.wall_contacts};
      MPI_Allreduce(MPI_IN_PLACE, c, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, parallel::comm());
      s1.pair_contacts = std::size_t(c[0]), s1.wall_contacts = std::size_t(c[1]);
    }
    if (!parallel::is_root()) continue;
    const DemTimings& tm = dem.timings();
    std::printf(
        "bench=dem_peer ranks=%d threads=%d particles=%zu steps=%ld particle_steps_per_s=%.4g contacts_s=%.3f "
        "neighbour_s=%.3f integrate_s=%.3f walls_s=%.3f total_s=%.3f rebuilds=%lld pair_candidates=%zu "
        "pair_contacts=%zu wall_contacts=%zu skin=%.3g outside=%zu cpu_s=%.3f particle_steps_per_cpu_s=%.4g simd=%s exchange_s=%.3f redistribute_s=%.3f ghosts=%zu\n",
        ranks, threads, packing.n_owned, steps, double(packing.n_owned) * double(steps) / wall, tm.contacts,
        tm.neighbour, tm.integrate, tm.walls, wall, (long long)(s1.rebuilds - s0.rebuilds),
        s1.pair_candidates, s1.pair_contacts, s1.wall_contacts, dem.skin(), outside, cpu,
        double(packing.n_owned) * double(steps) * threads * ranks / cpu, dem.simd_isa().c_str(), tm.exchange, tm.redistribute, dem.ghost_particles());
    std::fflush(stdout);
  }
  return 0;
}

// A missing or bad packing file is reported, not left to std::terminate.
int main(int argc, char** argv) {
  parallel::init_if_launched(&argc, &argv);
  int rc = 0;
  try {
    rc = bench_main(argc, argv);
  } catch (const std::exception& e) {
    parallel::abort_all(std::string("bench_dem_peer: ") + e.what(), 2);
  }
  parallel::finalize();
  return rc;
}
