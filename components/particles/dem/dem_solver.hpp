#pragma once
// The DEM engine: spheres with Hertz-Mindlin contacts, plane walls with motion laws, prescribed
// particles, velocity Verlet, cell + Verlet neighbour lists, OpenMP. Standalone of the component
// framework; copy-in/copy-out with vb::ParticleSet (whose order it never changes).
//
// Typical use:
//   MaterialTable mats; mats.add(Material{...});       // pair coefficients derived in the ctor
//   DemSolver dem(settings, mats);
//   dem.add_wall(Wall({0,0,0}, {0,0,1}).moving(shaker, {0,0,1}));
//   dem.set_gravity(constant_gravity({0,0,-9.81}));
//   dem.initialise(particles, 0.0);
//   dem.run(1000); dem.copy_to(particles);
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "components/particles/dem/contact_forces.hpp"
#include "components/particles/dem/decomposition.hpp"
#include "components/particles/dem/diagnostics.hpp"
#include "components/particles/dem/material.hpp"
#include "components/particles/dem/neighbour_list.hpp"
#include "components/particles/dem/particle_store.hpp"
#include "components/particles/dem/time_step_check.hpp"
#include "components/particles/dem/wall.hpp"
#include "framework/core/state_archive.hpp"
#include "framework/data/particle_set.hpp"
#include "framework/motion/motion_law.hpp"

namespace vb::dem {

// Gravity (or any uniform body acceleration) as a function of time, evaluated at each step's time.
using GravityLaw = std::function<Eigen::Vector3d(double)>;
GravityLaw constant_gravity(const Eigen::Vector3d& g);
// The moving frame of a shaker displaced by law(t) along `axis`: g - delta''(t) axis.
GravityLaw moving_frame_gravity(const Eigen::Vector3d& g, MotionLawPtr shaker, const Eigen::Vector3d& axis);

// The motion of every prescribed particle: x(t) = x_ref + delta(t) axis, v(t) = delta'(t) axis,
// with x_ref = x(t0) - delta(t0) axis taken at initialise().
struct PrescribedMotion {
  MotionLawPtr law;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

struct DemSettings {
  double dt = 1e-6;                 // s
  Eigen::Vector3d domain_lo = Eigen::Vector3d::Zero();  // the cell grid, and the "outside" count
  Eigen::Vector3d domain_hi = Eigen::Vector3d::Ones();
  // m; < 0: chosen by the solver, starting at 0.1 x the largest diameter and chosen again at
  // every rebuild from how fast the last list expired (kernels/skin_choice.hpp).
  double skin = -1.0;
  int sort_interval = 10;           // spatial sort every this many rebuilds (0: only at set-up)
  // Leave prescribed particles out of the neighbour search (no contacts at all). Only valid when
  // a wall separates them from the free particles: give its index as `separating_wall` and it is
  // checked at set-up and at every rebuild.
  bool exclude_prescribed_from_search = false;
  int separating_wall = -1;
  bool allow_large_dt = false;      // accept dt > T_R
  // false skips the set-up check of dt altogether; only for measuring the bare integration past
  // the limits (the step sweep of tests/hard), never set by the pipeline.
  bool check_time_step = true;
  double characteristic_speed = 1.0;  // m/s, for the reported Hertz contact duration
  // NaN/Inf check of positions, velocities, forces and torques in every step (the state left by
  // the last force evaluation), throwing vb::RunError with the particle's index, id and time.
  bool check_finite = true;
  // Initial overlaps (hard case 2 of issue 6, tests/hard/README.md). At initialise(), pairs that
  // overlap by more than `max_initial_overlap` x the smaller diameter (walls: x the diameter)
  // are refused (vb::RunError with their count and the deepest pair) unless a start-up
  // relaxation is configured: for t < relax_time every free particle then drifts at most at
  // relax_max_speed in each step (the kicked velocity is scaled down before the drift), so the
  // stored elastic energy is taken out instead of launching the particles; at relax_time the
  // overlaps must be back under the limit, or the run stops saying so.
  double max_initial_overlap = 0.05;
  double relax_time = 0.0;       // s (simulated time from t = 0); 0 = off
  double relax_max_speed = 0.0;  // m/s, > 0 when relax_time > 0
  // Free particles whose centre leaves the domain box stop the run (vb::RunError naming each one,
  // its position, the face it crossed and the time), checked at every step: the cell grid clamps
  // escaped particles into its edge cells, so they would go on silently otherwise.
  bool stop_outside_domain = true;
  int threads = 0;                  // 0: omp_get_max_threads() at each step
  // The contact kernel's SIMD width: "auto" (the widest this CPU has) or "sse2", "avx2",
  // "avx512". All give bitwise the same results; the choice only changes the speed.
  std::string simd = "auto";
  // Over MPI ranks: columns along x x rows along z of the subdomains; {0, 0}: chosen from the
  // bed's shape (decomposition.hpp, choose_grid_shape).
  std::array<int, 2> rank_grid = {0, 0};
};

// Wall-clock seconds per phase, summed over steps.
struct DemTimings {
  double contacts = 0.0, neighbour = 0.0, integrate = 0.0, walls = 0.0;
  // Where `neighbour` goes: the test run at every step (placing the walls, deciding on a
  // rebuild), the spatial sorts, and the rebuilds' own phases; the rest of it is the checks
  // after a rebuild (separation, domain clearance).
  double neighbour_check = 0.0, neighbour_sort = 0.0;
  // Over ranks (part of `integrate`): the ghosts' exchange and the box's reduction each step,
  // waiting for the slowest rank included; and the rebuilds' redistribution (part of
  // neighbour_sort): migration, ghosts, the new order.
  double exchange = 0.0, redistribute = 0.0;
  RebuildTimings rebuild;
};

struct DemStats {
  std::int64_t rebuilds = 0, sorts = 0;
  std::size_t pair_candidates = 0, pair_contacts = 0, wall_candidates = 0, wall_contacts = 0;
  // What made the steps' rebuilds necessary (the first test of rebuild_needed that failed): the
  // particles' relative displacements, a wall's approach, the prescribed particles' motion.
  std::int64_t rebuilds_for_pairs = 0, rebuilds_for_walls = 0, rebuilds_for_prescribed = 0;
};

class DemSolver {
 public:
  DemSolver(DemSettings settings, MaterialTable materials);

  // Set-up, before initialise().
  std::size_t add_wall(Wall wall);
  void set_gravity(GravityLaw g);
  void set_prescribed_motion(PrescribedMotion m);

  // Copies the particles in (all n_owned; ghosts are not supported yet), checks the time step,
  // builds the lists and evaluates the forces at t0.
  void initialise(const ParticleSet& particles, double t0 = 0.0);

  void step();
  void run(std::int64_t steps);

  // External force per particle (e.g. gas drag), in ParticleSet order; kept until replaced.
  void set_external_forces(const std::vector<Eigen::Vector3d>& f);
  // Copies position, velocity, angular velocity (all at time()), force and torque out, in
  // ParticleSet order. Prescribed particles get their law's state and zero force (their contact
  // forces are not accumulated).
  // Over ranks, `whole` = false writes only this rank's share (its free particles, the prescribed
  // ones in its subdomain) and lists them in particles.share, with no communication; true gives
  // every rank the whole set (a collective), with the share listed as well.
  void copy_to(ParticleSet& particles, bool whole = true) const;
  // The contacts of each particle now, in ParticleSet order (resized to the particle count): the
  // particles and walls it touches by the force loop's own tests, so over all particles the sum
  // is 2 x stats().pair_contacts + stats().wall_contacts. Saturates at 65535. A pass over the
  // neighbour lists, a fraction of a step's contact work (particles/dem does it only when read).
  void count_contacts(std::vector<std::uint16_t>& out) const;

  // Rebuilds the neighbour lists now (optionally with a spatial sort); the physics is unchanged.
  void force_rebuild(bool sort);
  // Re-evaluates forces and torques at the current state and time, without advancing the contact
  // histories. Velocity Verlet's next half-kick uses these forces, so call it after changing
  // gravity, external forces or walls between steps (e.g. after loading a state into a solver
  // with other walls or gravity). A continued restart must not call it (it would not be bitwise).
  void recompute_forces();
  // Forgets every contact's tangential history (diagnostics: shows what the history carries).
  void clear_contact_history() { list_.restore({}, {}); }

  // Complete state under keys "dem.*" (particles in the solver's order, contact histories keyed
  // by global ids, the lists' reference positions and counters): a run continued from
  // load_state() with the same thread count is bitwise the run that was saved. Load into a solver
  // constructed with the same settings, materials, walls, gravity and prescribed motion
  // (initialise() is not needed).
  void save_state(StateArchive& archive) const;
  void load_state(const StateArchive& archive);

  double time() const { return t0_ + double(steps_) * settings_.dt; }
  std::int64_t steps_done() const { return steps_; }
  // Particles the solver integrates (the prescribed ones are placed by their law, never integrated);
  // over ranks, this rank's.
  std::size_t free_particles() const { return distributed_ ? owned_free_ : store_.n_free; }
  // Over ranks (issue 13): this rank, the rank count, the ghosts held here, and how often the
  // slabs' cuts were moved to even out the counts.
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  std::size_t ghost_particles() const { return distributed_ ? store_.n_free - owned_free_ : 0; }
  std::int64_t rebalances() const { return rebalances_; }
  const RankGrid& rank_grid() const { return cuts_; }
  const DemSettings& settings() const { return settings_; }
  const TimeStepReport& time_step_report() const { return dt_report_; }
  std::size_t count_outside_domain() const;
  DemTimings timings() const {
    DemTimings t = timings_;
    t.rebuild = list_.timings;
    return t;
  }
  void reset_timings() { timings_ = {}, list_.timings = {}; }
  DemStats stats() const;
  const std::vector<Wall>& walls() const { return walls_; }
  // The wall states the last force evaluation used: positions at time(), surface velocities at
  // the contacts' velocity time level (integrator.hpp), i.e. what entered the contact forces.
  const std::vector<WallState>& wall_states() const { return wall_now_; }
  double skin() const { return skin_; }
  // The contact kernel in use: "sse2", "avx2" or "avx512".
  const std::string& simd_isa() const { return kernel_isa_; }

 private:
  int thread_count() const;
  void rebuild(bool sort);
  void check_separation() const;
  void adapt_skin();
  void build_cell_grid();
  void compute_forces(double t, double history_dt);
  enum class RebuildCause { none, pairs, walls, prescribed };
  RebuildCause rebuild_needed(const struct DisplacementBox& moved) const;
  void finish_setup();
  void check_domain(const struct DisplacementBox& moved);
  void check_initial_overlaps();
  void end_of_relaxation();
  [[noreturn]] void throw_outside(const std::vector<OutsideParticle>& out) const;

  // Over ranks (dem_ranks.cpp; decomposition.hpp for the slabs). A history keyed by global ids,
  // as it travels to the ranks that own either particle after a rebuild.
  struct IdPairHistory {
    std::uint64_t a, b;
    Vec3 xi;  // of a relative to b
  };
  struct IdWallHistory {
    std::uint64_t id;
    std::uint64_t wall;
    Vec3 xi;
  };
  bool is_owned(std::size_t k) const { return k < store_.n_free && (store_.ghost.empty() || !store_.ghost[k]); }
  // Keeps only this rank's slab of the whole particle set that initialise() read.
  void keep_own_slab();
  // The rebuild's part over ranks: new cuts if the counts drifted apart, particles to their new
  // owners with the histories of their pairs and walls, ghosts to the ranks that need them, and
  // the store in (sort_cell, id) order (after computing new sort cells when `sort`).
  void redistribute(bool sort, std::vector<IdPairHistory>& pairs, std::vector<IdWallHistory>& walls);
  // After the lists are built: the histories put back, and what every rank must decide alike
  // (wall clearances, domain clearance, the skin's counts) reduced over ranks.
  void finish_distributed_build(std::vector<IdPairHistory>& pairs, std::vector<IdWallHistory>& walls);
  // Every step: the owners' positions and velocities into the ghosts.
  void exchange_ghosts();
  // The whole particle set's state on every rank (a collective), for copy_to and the counts.
  void copy_to_from_ranks(ParticleSet& particles) const;
  void copy_share_to(ParticleSet& particles) const;
  // Their parts: the set's size checked and its share emptied; this rank's free particles'
  // states (ParticleSet index first); the prescribed particles (all, or this rank's share).
  void prepare_particle_set(ParticleSet& particles) const;
  std::vector<std::array<double, 16>> own_states() const;
  void copy_prescribed_to(ParticleSet& particles, bool only_mine) const;
  void count_contacts_over_ranks(std::vector<std::uint16_t>& out) const;
  std::size_t count_outside_over_ranks() const;
  void owned_contacts(std::size_t& pairs, std::size_t& walls) const;  // this rank's, no communication
  // Whether list entry k of the pairs (row particle i) or of the walls touches now, by the force
  // loop's own tests and arithmetic (contact_forces.cpp), for the contact counts.
  bool pair_entry_touching(std::uint32_t i, std::uint32_t k) const {
    const PosRad& a = store_.pos[i];
    const PosRad& b = store_.pos[list_.nbr[k]];
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    const double rsum = a.r + b.r;
    return dx * dx + dy * dy + dz * dz < rsum * rsum;
  }
  bool wall_entry_touching(std::size_t k) const {
    const std::uint32_t i = list_.wall_particle[k];
    const std::uint16_t w = list_.wall_index[k];
    const WallState& ws = wall_now_[w];
    const PosRad& p = store_.pos[i];
    const double d = dot(Vec3{p.x, p.y, p.z} - Vec3(ws.point), Vec3(ws.normal));
    return !(d >= p.r || d <= -p.r || (walls_[w].is_bounded() && !walls_[w].covers({p.x, p.y, p.z}, ws)));
  }
  void reduce_box(struct DisplacementBox& box) const;
  // Over ranks, where only some ranks see what went wrong: whether any rank has, and a failure
  // that every rank throws with the message of the lowest rank that saw it (RunErrorOnEveryRank).
  bool any_rank(bool mine) const;
  std::string message_of_lowest_rank(const std::string& mine) const;  // "" where a rank saw nothing
  [[noreturn]] void fail_on_every_rank(const std::string& mine) const;
  // The whole state as one rank would hold it (same order, same history lists), on every rank.
  void gather_state(ParticleStore& store, std::vector<Eigen::Vector3d>& built_at, std::vector<PairHistory>& pairs,
                    std::vector<WallHistory>& walls) const;  // this rank's box in, the global box out

  bool distributed_ = false;
  int rank_ = 0, ranks_ = 1;
  RankGrid cuts_;
  GridShape grid_shape_{0, 0};  // columns x rows, chosen at the first cut
  RankGrid balanced_rank_grid(bool reduce);  // cuts from the owned particles (summed over ranks if reduce)
  std::size_t owned_free_ = 0;          // free particles this rank owns
  std::size_t total_particles_ = 0;     // in the whole ParticleSet (all ranks)
  std::size_t global_candidates_ = 0, global_half_skin_ = 0, global_free_ = 0;
  std::int64_t rebalances_ = 0;
  std::vector<std::vector<std::uint32_t>> ghost_send_, ghost_recv_;  // per rank, store indices in order
  std::vector<std::vector<double>> send_buffer_, recv_buffer_;

  DemSettings settings_;
  MaterialTable materials_;
  std::vector<Wall> walls_;
  GravityLaw gravity_;
  PrescribedMotion prescribed_;
  bool initialised_ = false;

  ParticleStore store_;
  // Over ranks: the store before the last redistribution (its memory, for the next one) and the
  // store index of each id (finish_distributed_build's table).
  ParticleStore spare_store_;
  std::vector<std::uint32_t> index_of_id_;
  NeighbourList list_;
  CellGrid grid_;
  std::vector<std::vector<ForceTorque>> spill_;
  std::vector<WallState> wall_now_, wall_built_;
  Kinematics prescribed_built_;
  // The point the sweep measures the displacements' reach from (DisplacementBox): the centre of
  // the previous step's box, zero right after a rebuild. A function of the state (positions and
  // built_at), so a loaded state recomputes it.
  Eigen::Vector3d reach_centre_ = Eigen::Vector3d::Zero();
  double skin_ = 0.0;
  double r_max_ = 0.0;             // the largest radius (free and prescribed), m
  std::int64_t steps_built_ = 0;   // steps_ at the last build
  double t0_ = 0.0, t_built_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t rebuilds_ = 0, sorts_ = 0, rebuilds_since_sort_ = 0;
  std::int64_t rebuilds_for_[4] = {0, 0, 0, 0};  // by RebuildCause
  std::size_t pair_contacts_ = 0, wall_contacts_ = 0;
  bool rolling_ = false;
  bool half_step_ = false;  // stored velocities are v(t - dt/2) (after a step), see integrator.hpp
  void (*kernel_)(Batch&, const PairLoop&, bool, bool) = nullptr;
  PairFilter filter_ = nullptr;
  std::string kernel_isa_;
  TimeStepReport dt_report_;
  DomainClearance clearance_{};  // of the free particles at the last rebuild
  bool relaxing_ = false;         // inside the start-up relaxation
  DemTimings timings_;
};

}  // namespace vb::dem
