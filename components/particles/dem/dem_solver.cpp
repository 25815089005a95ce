#include "components/particles/dem/dem_solver.hpp"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "components/particles/dem/diagnostics.hpp"
#include "components/particles/dem/integrator.hpp"
#include "components/particles/dem/kernels/skin_choice.hpp"
#include "components/particles/dem/pair_batch.hpp"
#include "components/particles/dem/spatial_sort.hpp"
#include "framework/core/errors.hpp"
#include "framework/parallel/ranks.hpp"

#include <spdlog/spdlog.h>

namespace vb::dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
}  // namespace

GravityLaw constant_gravity(const Eigen::Vector3d& g) {
  return [g](double) { return g; };
}

GravityLaw moving_frame_gravity(const Eigen::Vector3d& g, MotionLawPtr shaker, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d u = axis.normalized();
  return [g, shaker = std::move(shaker), u](double t) -> Eigen::Vector3d {
    return g - shaker->at(t).acceleration * u;
  };
}

DemSolver::DemSolver(DemSettings settings, MaterialTable materials)
    : settings_(std::move(settings)), materials_(std::move(materials)),
      gravity_(constant_gravity({0.0, 0.0, -9.81})) {
  if (!(settings_.dt > 0.0)) throw ConfigError("DEM: dt must be > 0");
  if (!(settings_.domain_hi.array() > settings_.domain_lo.array()).all())
    throw ConfigError("DEM: the domain box must have domain_hi > domain_lo on every axis");
  if (materials_.size() == 0) throw ConfigError("DEM: no materials");
  if (!(settings_.max_initial_overlap >= 0.0)) throw ConfigError("DEM: max_initial_overlap must be >= 0");
  if (settings_.relax_time > 0.0 && !(settings_.relax_max_speed > 0.0))
    throw ConfigError("DEM: a start-up relaxation (relax_time > 0) needs relax_max_speed > 0");
  materials_.finalise();
  rolling_ = materials_.any_rolling_friction();
  // Over ranks (issue 13, dem_ranks.cpp): each rank owns a slab of the particles.
  distributed_ = parallel::active();
  rank_ = parallel::rank();
  ranks_ = parallel::size();
  const BatchKernel k = batch_kernel(settings_.simd);
  kernel_ = k.evaluate;
  filter_ = k.filter;
  list_.scan = k.scan;
  kernel_isa_ = k.isa;
}

std::size_t DemSolver::add_wall(Wall wall) {
  if (initialised_) throw ConfigError("DEM: walls must be added before initialise()");
  if (wall.material() >= materials_.size())
    throw ConfigError("DEM wall '" + wall.name() + "': unknown material " + std::to_string(wall.material()));
  walls_.push_back(std::move(wall));
  return walls_.size() - 1;
}

void DemSolver::set_gravity(GravityLaw g) { gravity_ = std::move(g); }

void DemSolver::set_prescribed_motion(PrescribedMotion m) {
  if (!m.law) throw ConfigError("DEM: the prescribed motion has no law");
  if (!(m.axis.norm() > 0.0)) throw ConfigError("DEM: the prescribed motion's axis is zero");
  m.axis.normalize();
  prescribed_ = std::move(m);
}

int DemSolver::thread_count() const {
  return settings_.threads > 0 ? settings_.threads : std::max(1, omp_get_max_threads());
}

void DemSolver::initialise(const ParticleSet& ps, double t0) {
  if (ps.n_ghost != 0) throw ConfigError("DEM: ghost particles are not supported yet");
  const std::size_t n = ps.n_owned;
  auto need = [&](std::size_t size, const char* what) {
    if (size < n) throw ConfigError(std::string("DEM: the particle set's '") + what + "' array is too short");
  };
  need(ps.position.size(), "position");
  need(ps.velocity.size(), "velocity");
  need(ps.angular_velocity.size(), "angular_velocity");
  need(ps.radius.size(), "radius");
  need(ps.mass.size(), "mass");
  need(ps.kind.size(), "kind");
  need(ps.material.size(), "material");
  need(ps.id.size(), "id");
  if (!prescribed_.law) prescribed_.law = std::make_shared<StationaryLaw>();

  // Free particles first, prescribed after, each in ParticleSet order until the first sort.
  std::vector<std::uint32_t> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == std::uint8_t(ParticleKind::free)) order.push_back(std::uint32_t(i));
  const std::size_t n_free = order.size();
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == std::uint8_t(ParticleKind::prescribed)) order.push_back(std::uint32_t(i));
  if (order.size() != n) throw ConfigError("DEM: a particle has an unknown kind");

  store_ = ParticleStore{};
  store_.resize(n);
  store_.n_free = n_free;
  const Kinematics k0 = prescribed_.law->at(t0);
  std::set<int> used_materials;
  double rmin = INFINITY, rmax = 0.0, mmin = INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    if (!(ps.radius[i] > 0.0) || !(ps.mass[i] > 0.0))
      throw ConfigError("DEM: particle " + std::to_string(i) + " has a radius or mass <= 0");
    if (ps.material[i] >= materials_.size())
      throw ConfigError("DEM: particle " + std::to_string(i) + " has unknown material " + std::to_string(ps.material[i]));
    const Eigen::Vector3d& x = ps.position[i];
    store_.pos[k] = {x.x(), x.y(), x.z(), ps.radius[i]};
    store_.vel[k] = {ps.velocity[i].x(), ps.velocity[i].y(), ps.velocity[i].z(),
                     ps.angular_velocity[i].x(), ps.angular_velocity[i].y(), ps.angular_velocity[i].z(),
                     k < n_free ? 1.0 / ps.mass[i] : 0.0, ps.material[i], 0};
    store_.mass[k] = ps.mass[i];
    store_.inv_inertia[k] = 1.0 / (0.4 * ps.mass[i] * ps.radius[i] * ps.radius[i]);
    store_.id[k] = ps.id[i];
    store_.source[k] = std::uint32_t(i);
    store_.reference[k] = k >= n_free ? Eigen::Vector3d(x - k0.displacement * prescribed_.axis) : x;
    if (k < n_free) {
      used_materials.insert(ps.material[i]);
      rmin = std::min(rmin, ps.radius[i]);
      mmin = std::min(mmin, ps.mass[i]);
    }
    rmax = std::max(rmax, ps.radius[i]);
  }
  set_prescribed(store_, k0.displacement, k0.velocity, prescribed_.axis, 1);

  if (n_free > 0 && settings_.check_time_step) {
    std::vector<int> pm(used_materials.begin(), used_materials.end()), wm;
    for (const Wall& w : walls_) wm.push_back(w.material());
    dt_report_ = check_time_step(materials_, pm, wm, rmin, mmin, settings_.dt,
                                 settings_.characteristic_speed, settings_.allow_large_dt);
  }
  skin_ = settings_.skin >= 0.0 ? settings_.skin : 0.2 * std::max(rmax, 1e-300);
  t0_ = t0;
  steps_ = 0;
  rebuilds_ = sorts_ = rebuilds_since_sort_ = 0;
  half_step_ = false;
  finish_setup();  // r_max_ and the grid from the whole set, alike on every rank
  total_particles_ = n;
  owned_free_ = store_.n_free;
  if (distributed_) keep_own_slab();
  rebuild(true);
  check_initial_overlaps();
  compute_forces(t0, 0.0);
  initialised_ = true;
}

void DemSolver::check_initial_overlaps() {
  relaxing_ = settings_.relax_time > 0.0 && time() < settings_.relax_time;
  OverlapSummary o = find_deep_overlaps(store_, list_, walls_, wall_now_, settings_.max_initial_overlap);
  if (distributed_) {
    // Decided alike on every rank (a pair at a slab face is seen by two ranks: the count is an
    // upper bound); the details are those of this rank's deepest, if it has one.
    std::uint64_t local = o.count, total = 0;
    MPI_Allreduce(&local, &total, 1, MPI_UINT64_T, MPI_SUM, parallel::comm());
    if (total == 0) return;
    if (o.count == 0) {
      const std::string msg = "DEM: initial overlaps deeper than " + std::to_string(100.0 * settings_.max_initial_overlap) +
                              " % of a diameter in other ranks' slabs";
      if (relaxing_) return;
      throw RunError(msg + "; fix the packing (e.g. pour it), or set relax_time and relax_max_speed");
    }
    o.count = std::size_t(total);
  }
  if (o.count == 0) return;
  std::ostringstream os;
  os << o.count << " initial overlaps deeper than " << 100.0 * settings_.max_initial_overlap
     << " % of a diameter at t = " << time() << " s; the deepest: particle " << store_.source[o.i] << " (id "
     << store_.id[o.i] << ")";
  if (o.wall >= 0) os << " and wall '" << walls_[o.wall].name() << "'";
  else os << " and particle " << store_.source[o.j] << " (id " << store_.id[o.j] << ")";
  os << " overlap by " << 100.0 * o.worst_fraction << " % of a diameter, at (" << store_.pos[o.i].x << ", "
     << store_.pos[o.i].y << ", " << store_.pos[o.i].z << ")";
  if (relaxing_) {
    spdlog::info("DEM: {}; relaxing them until t = {} s with speeds limited to {} m/s", os.str(),
                 settings_.relax_time, settings_.relax_max_speed);
    return;
  }
  throw RunError("DEM: " + os.str() +
                 ". Released at once their stored elastic energy would launch them: fix the packing (e.g. "
                 "pour it), or let the DEM separate them gently with relax_time and relax_max_speed, or "
                 "raise max_initial_overlap if such overlaps are intended");
}

void DemSolver::end_of_relaxation() {
  relaxing_ = false;
  const OverlapSummary o = find_deep_overlaps(store_, list_, walls_, wall_now_, settings_.max_initial_overlap);
  if (o.count == 0) {
    spdlog::info("DEM: start-up relaxation ended at t = {} s; deepest overlap {:.3g} % of a diameter", time(),
                 100.0 * o.worst_fraction);
    return;
  }
  std::ostringstream os;
  os << "DEM: the start-up relaxation ended at t = " << time() << " s with " << o.count
     << " overlaps still deeper than " << 100.0 * settings_.max_initial_overlap << " % of a diameter (deepest "
     << 100.0 * o.worst_fraction << " %, particle " << store_.source[o.i] << " (id " << store_.id[o.i]
     << ")); lengthen relax_time (separating an overlap h at relax_max_speed takes at least h / relax_max_speed)";
  throw RunError(os.str());
}

void DemSolver::check_domain(const DisplacementBox& moved) {
  if (!settings_.stop_outside_domain) return;
  // Every free particle moved by at most the box since the build, and had the clearance then
  // (at the build itself the box is zero: only a particle already outside, or not finite, scans).
  bool could_have_left = false;
  for (int c = 0; c < 3; ++c)
    could_have_left = could_have_left || !(-moved.lo[c] < clearance_.lo[c]) || !(moved.hi[c] < clearance_.hi[c]);
  if (!could_have_left) return;
  const std::vector<OutsideParticle> out = find_outside(store_, settings_.domain_lo, settings_.domain_hi);
  if (distributed_) {
    // The box and the clearance are global, so every rank gets here alike; the particles are
    // some ranks' only.
    if (!any_rank(!out.empty())) return;
    std::string mine;
    if (!out.empty()) try {
        throw_outside(out);
      } catch (const std::exception& e) {
        mine = e.what();
      }
    if (!initialised_) throw ConfigError(message_of_lowest_rank(mine));
    fail_on_every_rank(mine);
  }
  if (!out.empty()) throw_outside(out);
}

void DemSolver::throw_outside(const std::vector<OutsideParticle>& out) const {
  std::ostringstream os;
  os.precision(6);
  const Eigen::Vector3d& lo = settings_.domain_lo;
  const Eigen::Vector3d& hi = settings_.domain_hi;
  os << "DEM: " << out.size() << " particle" << (out.size() == 1 ? "" : "s") << " left the domain box [" << lo.x()
     << ", " << hi.x() << "] x [" << lo.y() << ", " << hi.y() << "] x [" << lo.z() << ", " << hi.z() << "] m";
  if (initialised_) os << " between t = " << time() - settings_.dt << " s and t = " << time() << " s (checked every step)";
  else os << " at set-up (t = " << time() << " s)";
  os << ":";
  const std::size_t shown = std::min<std::size_t>(out.size(), 5);
  for (std::size_t k = 0; k < shown; ++k) {
    const std::size_t i = out[k].index;
    const PosRad& p = store_.pos[i];
    const VelSpin& v = store_.vel[i];
    os << (k ? ";" : "") << " particle " << store_.source[i] << " (id " << store_.id[i] << ") at (" << p.x << ", "
       << p.y << ", " << p.z << ") through the " << out[k].face << " face (" << out[k].beyond << " m beyond), velocity ("
       << v.vx << ", " << v.vy << ", " << v.vz << ") m/s";
  }
  if (shown < out.size()) os << "; and " << out.size() - shown << " more";
  os << ". Close the gap in the walls there, or slow what launches them (a step too large for the impact speed "
        "gains energy: see tests/hard/README.md), or enlarge the domain if the walls really lie outside it";
  if (initialised_) throw RunError(os.str());
  throw ConfigError(os.str());
}

void DemSolver::finish_setup() {
  double rmax = 0.0;
  for (const PosRad& p : store_.pos) rmax = std::max(rmax, p.r);
  r_max_ = rmax;
  build_cell_grid();
  wall_now_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(time());
  if (settings_.exclude_prescribed_from_search &&
      (settings_.separating_wall < 0 || std::size_t(settings_.separating_wall) >= walls_.size()))
    throw ConfigError("DEM: excluding prescribed particles from the neighbour search needs the index of the "
                      "wall that separates them from the free particles (separating_wall)");
}

void DemSolver::rebuild(bool sort) {
  std::vector<std::uint32_t> renumber;
  std::vector<IdPairHistory> carried_pairs;
  std::vector<IdWallHistory> carried_walls;
  if (distributed_) {
    // Migration, ghosts and the order (dem_ranks.cpp); the lists start empty and get their
    // histories by id.
    const Clock::time_point c0 = Clock::now();
    redistribute(sort, carried_pairs, carried_walls);
    list_.forget();
    if (sort) ++sorts_, rebuilds_since_sort_ = 0;
    else ++rebuilds_since_sort_;
    const double spent = seconds(c0, Clock::now());
    timings_.redistribute += spent;
    timings_.neighbour_sort += spent;
  } else if (sort) {
    const Clock::time_point c0 = Clock::now();
    const std::vector<std::uint32_t> order = spatial_order(store_, grid_);
    store_.permute(order);
    for (std::size_t k = 0; k < store_.size(); ++k)
      store_.sort_cell[k] = grid_.cell_of(store_.pos[k].x, store_.pos[k].y, store_.pos[k].z);
    renumber.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) renumber[order[k]] = std::uint32_t(k);
    ++sorts_;
    rebuilds_since_sort_ = 0;
    timings_.neighbour_sort += seconds(c0, Clock::now());
  } else {
    ++rebuilds_since_sort_;
  }
  list_.threads = thread_count();
  reach_centre_.setZero();
  steps_built_ = steps_;
  list_.rebuild(store_, grid_, skin_, !settings_.exclude_prescribed_from_search, walls_, wall_now_, renumber);
  if (distributed_) finish_distributed_build(carried_pairs, carried_walls);
  wall_built_ = wall_now_;
  t_built_ = time();
  prescribed_built_ = prescribed_.law->at(t_built_);
  ++rebuilds_;
  if (settings_.exclude_prescribed_from_search) check_separation();
  clearance_ = domain_clearance(store_, settings_.domain_lo, settings_.domain_hi);
  if (distributed_) {
    MPI_Allreduce(MPI_IN_PLACE, clearance_.lo, 3, MPI_DOUBLE, MPI_MIN, parallel::comm());
    MPI_Allreduce(MPI_IN_PLACE, clearance_.hi, 3, MPI_DOUBLE, MPI_MIN, parallel::comm());
  }
  check_domain(DisplacementBox{});
}

void DemSolver::adapt_skin() {
  // From the list that just expired (kernels/skin_choice.hpp): all counts, so deterministic.
  SkinObservation o;
  o.skin = skin_;
  o.steps = double(steps_ - steps_built_);
  // Over ranks: the sums over all ranks (finish_distributed_build), so every rank chooses alike.
  o.candidates = double(distributed_ ? global_candidates_ : list_.nbr.size());
  o.candidates_half_skin = double(distributed_ ? global_half_skin_ : list_.candidates_half_skin);
  o.free_particles = double(distributed_ ? global_free_ : store_.n_free);
  o.largest_diameter = 2.0 * r_max_;
  const double s = choose_skin(o);
  if (s == skin_) return;
  skin_ = s;
  build_cell_grid();
}

void DemSolver::build_cell_grid() {
  // Cells one cutoff wide (the largest diameter plus the skin): every pair within the cutoff
  // lies in neighbouring cells.
  grid_ = CellGrid(settings_.domain_lo, settings_.domain_hi, 2.0 * r_max_ + skin_);
}

void DemSolver::check_separation() const {
  const Wall& plate = walls_[settings_.separating_wall];
  const WallState& s = wall_now_[settings_.separating_wall];
  for (std::size_t k = 0; k < store_.size(); ++k) {
    const PosRad& p = store_.pos[k];
    const double d = plate.distance({p.x, p.y, p.z}, s);
    const bool prescribed = k >= store_.n_free;
    // Touching the plate is fine (1e-9 R of slack for the rounding of two moving positions).
    if (prescribed ? d + p.r > 1e-9 * p.r : d < 0.0) {
      std::ostringstream os;
      os << "DEM: " << (prescribed ? "prescribed" : "free") << " particle " << store_.source[k] << " (id "
         << store_.id[k] << ") is on the wrong side of the separating wall '" << plate.name()
         << "' at t = " << time() << " s (signed distance " << d << " m): prescribed particles "
         << "cannot be left out of the neighbour search";
      if (initialised_) throw RunError(os.str());
      throw ConfigError(os.str());
    }
  }
}

DemSolver::RebuildCause DemSolver::rebuild_needed(const DisplacementBox& moved) const {
  // Every free particle's displacement since the build lies within D = moved.reach[0] of the
  // point c the sweep measured from (reach_centre_), |dx_i - c| <= D, and at most one particle
  // is further than D2 = moved.reach[1]. A pair left out of the list had a gap of at least
  // `skin`, which can have closed by |dx_i - dx_j| <= D + D2 since; a wall's non-candidates had a
  // gap >= its clearance, closing by at most D + the wall's approach relative to c; and a
  // prescribed particle (all move by one law) by at most D + |dx_p - c|. A bed that moves as a
  // whole with its shaker therefore keeps its lists; one fast particle alone does not force a
  // rebuild until a second one has moved as well. (The bound of the box's half-diagonal that
  // this replaces rebuilt 1.5-2 times as often in shaken and bubbling beds, bench_dem_moving.)
  const Eigen::Vector3d& c = reach_centre_;
  const double d = moved.reach[0];
  if (d + moved.reach[1] > skin_) return RebuildCause::pairs;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (d + walls_[w].approach_bound(wall_built_[w], wall_now_[w], c) > list_.wall_clearance[w])
      return RebuildCause::walls;
  if (!settings_.exclude_prescribed_from_search && store_.size() > store_.n_free) {
    const double p = prescribed_.law->at(time()).displacement - prescribed_built_.displacement;
    if (d + (p * prescribed_.axis - c).norm() > skin_) return RebuildCause::prescribed;
  }
  return RebuildCause::none;
}

void DemSolver::compute_forces(double t, double history_dt) {
  if (distributed_) exchange_ghosts();
  const int nt = thread_count();
  if (nt != list_.threads) list_.partition(nt);
  reset_forces(store_, gravity_(t), nt);
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(t);
  const ContactContext ctx{materials_.pair_table(), int(materials_.size()), history_dt, rolling_, kernel_, filter_};
  const ContactCounts n = add_contact_forces(store_, list_, walls_, wall_now_, ctx, spill_);
  pair_contacts_ = n.pairs;
  wall_contacts_ = n.walls;
  if (settings_.check_finite)
    if (auto bad = find_non_finite(store_)) throw_non_finite(store_, *bad, t);
}

void DemSolver::recompute_forces() {
  if (!initialised_) throw RunError("DEM: recompute_forces() before initialise() or load_state()");
  if (half_step_) finish_half_kick(store_, settings_.dt, thread_count());  // with the old forces
  half_step_ = false;
  compute_forces(time(), 0.0);
}

void DemSolver::step() {
  if (!initialised_) throw RunError("DEM: step() before initialise() or load_state()");
  const int nt = thread_count();
  if (nt != list_.threads) list_.partition(nt);
  const double dt = settings_.dt;
  const double t = t0_ + double(steps_ + 1) * dt;
  const double t_half = t - 0.5 * dt;  // the contacts' velocity time level (integrator.hpp)
  PrescribedState presc;
  if (store_.size() > store_.n_free)
    presc = {prescribed_.law->at(t).displacement, prescribed_.law->at(t_half).velocity, prescribed_.axis};
  const Eigen::Vector3d g = gravity_(t);
  const ContactContext ctx{materials_.pair_table(), int(materials_.size()), dt, rolling_, kernel_, filter_};
  const bool whole = !half_step_;
  spill_.resize(nt);
  if (relaxing_) limit_drift_speeds(store_, dt, settings_.relax_max_speed, whole);

  // After the sweep (kick, drift, prescribed particles): check, advance the clock, place the
  // walls and decide on a rebuild. Returns whether the contacts can follow at once.
  DisplacementBox moved;
  Clock::time_point c1, c2;
  auto between = [&]() {
    c1 = Clock::now();
    if (settings_.check_finite && !moved.finite) return false;
    half_step_ = true;
    ++steps_;  // time() is now t
    for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(t, t_half);
    const RebuildCause cause = rebuild_needed(moved);
    ++rebuilds_for_[int(cause)];
    const bool rebuild_now = cause != RebuildCause::none;
    reach_centre_ = box_centre(moved);  // the next step's (a rebuild sets it to zero)
    c2 = Clock::now();
    timings_.neighbour_check += seconds(c1, c2);
    return !rebuild_now;
  };
  auto fail_if_not_finite = [&] {
    // The forces of the last evaluation (at time()) made the state non-finite. Over ranks the box
    // says so on every rank, and only the ranks holding the particle know which.
    if (!settings_.check_finite || moved.finite) return;
    if (!distributed_) {
      if (auto bad = find_non_finite(store_)) throw_non_finite(store_, *bad, time());
      return;
    }
    std::string mine;
    if (auto bad = find_non_finite(store_)) try {
        throw_non_finite(store_, *bad, time());
      } catch (const RunError& e) {
        mine = e.what();
      }
    fail_on_every_rank(mine);
  };
  auto rebuild_now = [&] {
    const bool sort = settings_.sort_interval > 0 && rebuilds_since_sort_ + 1 >= settings_.sort_interval;
    if (settings_.skin < 0.0) adapt_skin();
    rebuild(sort);
    c2 = Clock::now();
  };

  const Clock::time_point c0 = Clock::now();
  ContactCounts n;
  if (nt == 1 || distributed_) {
    // Over ranks the ghosts' states and the global box come between the sweep and the contacts,
    // outside any OpenMP region.
    moved = verlet_step(store_, list_.built_at, dt, g, whole, presc, reach_centre_, nt);
    if (distributed_) {
      const Clock::time_point e0 = Clock::now();
      exchange_ghosts();
      reduce_box(moved);
      timings_.exchange += seconds(e0, Clock::now());
    }
    if (!between()) {
      fail_if_not_finite();
      rebuild_now();
    }
    n = nt == 1 ? contact_forces_in_region(0, store_, list_, walls_, wall_now_, ctx, spill_)
                : add_contact_forces(store_, list_, walls_, wall_now_, ctx, spill_);
  } else {
    // One OpenMP region per step in the common case (the sweep, then the contacts), so the team
    // is woken once; a step that rebuilds its lists leaves the region to do so.
    std::vector<DisplacementBox> parts(nt);
    std::vector<ContactCounts> counts(nt);
    bool go_on = false;
#pragma omp parallel num_threads(nt)
    {
      const int th = omp_get_thread_num();
      parts[th] = verlet_step_block(store_, list_.built_at, dt, g, whole, presc, reach_centre_, th, nt);
#pragma omp barrier
#pragma omp single
      {
        moved = merge_boxes(parts);
        go_on = between();
      }
      if (go_on) counts[th] = contact_forces_in_region(th, store_, list_, walls_, wall_now_, ctx, spill_);
    }
    if (go_on) {
      n = counts[0];
      for (int th = 1; th < nt; ++th) n.pairs += counts[th].pairs, n.walls += counts[th].walls;
    } else {
      fail_if_not_finite();
      rebuild_now();
      n = add_contact_forces(store_, list_, walls_, wall_now_, ctx, spill_);
    }
  }
  pair_contacts_ = n.pairs;
  wall_contacts_ = n.walls;
  check_domain(moved);
  if (relaxing_ && time() >= settings_.relax_time) end_of_relaxation();
  timings_.integrate += seconds(c0, c1);
  timings_.neighbour += seconds(c1, c2);
  timings_.contacts += n.pair_seconds;
  timings_.walls += n.wall_seconds;
}

void DemSolver::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void DemSolver::force_rebuild(bool sort) {
  if (!initialised_) throw RunError("DEM: force_rebuild() before initialise()");
  rebuild(sort);
}

void DemSolver::set_external_forces(const std::vector<Eigen::Vector3d>& f) {
  // In ParticleSet order; over ranks each takes its own particles' (the writer may have filled
  // only its share, ParticleSet::share: the ghosts' are not read, their owners apply them).
  const std::size_t n = distributed_ ? total_particles_ : store_.size();
  if (f.size() != n)
    throw RunError("DEM: " + std::to_string(f.size()) + " external forces for " + std::to_string(n) + " particles");
  store_.has_external = false;
  bool finite = true;
  std::size_t first_bad = 0;
  for (std::size_t k = 0; k < store_.n_free; ++k) {
    if (distributed_ && !is_owned(k)) continue;
    const Eigen::Vector3d& e = store_.external[k] = f[store_.source[k]];
    store_.has_external = store_.has_external || !e.isZero(0.0);
    if (finite && !e.allFinite()) finite = false, first_bad = k;
  }
  if (distributed_ && settings_.check_finite) {
    // Agreed by every rank; the message names the bad force with the lowest ParticleSet index.
    std::uint64_t bad = finite ? std::numeric_limits<std::uint64_t>::max() : std::uint64_t(store_.source[first_bad]);
    if (!finite)
      for (std::size_t k = 0; k < store_.n_free; ++k)
        if (is_owned(k) && !store_.external[k].allFinite()) bad = std::min<std::uint64_t>(bad, store_.source[k]);
    MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_UINT64_T, MPI_MIN, parallel::comm());
    if (bad != std::numeric_limits<std::uint64_t>::max()) {
      std::ostringstream os;
      std::string mine;
      for (std::size_t k = 0; k < store_.n_free; ++k)
        if (is_owned(k) && store_.source[k] == bad) {
          const Eigen::Vector3d& e = store_.external[k];
          os << "DEM: non-finite external force (" << e.x() << ", " << e.y() << ", " << e.z() << ") N on particle "
             << bad << " at t = " << time() << " s, from the component that writes the DEM's fluid_forces (the gas coupling)";
          mine = os.str();
        }
      fail_on_every_rank(mine);
    }
    return;
  }
  if (settings_.check_finite && !finite) {
    // Caught before the step that would use it, naming the particle that receives it.
    const std::size_t k = first_bad;
    const Eigen::Vector3d& e = store_.external[k];
    std::ostringstream os;
    os << "DEM: non-finite external force (" << e.x() << ", " << e.y() << ", " << e.z() << ") N on particle "
       << store_.source[k] << " (id " << store_.id[k] << ") at t = " << time()
       << " s, from the component that writes the DEM's fluid_forces (the gas coupling)";
    os.precision(17);
    os << "; position (" << store_.pos[k].x << ", " << store_.pos[k].y << ", " << store_.pos[k].z << ")";
    throw RunError(os.str());
  }
}

void DemSolver::copy_to(ParticleSet& ps, bool whole) const {
  if (distributed_) return whole ? copy_to_from_ranks(ps) : copy_share_to(ps);
  const std::size_t n = store_.size();
  if (ps.n_owned != n || ps.position.size() < n || ps.velocity.size() < n || ps.angular_velocity.size() < n)
    throw RunError("DEM: copy_to() into a particle set of a different size");
  ps.force.resize(std::max(ps.force.size(), n));
  ps.torque.resize(std::max(ps.torque.size(), n));
  const Eigen::Vector3d prescribed_velocity = prescribed_.law->at(time()).velocity * prescribed_.axis;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = store_.source[k];
    const PosRad& p = store_.pos[k];
    ps.position[i] = {p.x, p.y, p.z};
    if (k < store_.n_free) {
      const VelSpin& v = store_.vel[k];
      if (half_step_) {
        whole_step_velocity(store_, k, settings_.dt, ps.velocity[i], ps.angular_velocity[i]);
      } else {
        ps.velocity[i] = {v.vx, v.vy, v.vz};
        ps.angular_velocity[i] = {v.wx, v.wy, v.wz};
      }
      const ForceTorque& f = store_.ft[k];
      ps.force[i] = {f.fx, f.fy, f.fz};
      ps.torque[i] = {f.tx, f.ty, f.tz};
    } else {
      ps.velocity[i] = prescribed_velocity;  // the law's at this step's time, exactly
      ps.angular_velocity[i].setZero();
      ps.force[i].setZero();
      ps.torque[i].setZero();
    }
  }
}

void DemSolver::count_contacts(std::vector<std::uint16_t>& out) const {
  if (distributed_) return count_contacts_over_ranks(out);
  std::vector<std::uint32_t> n(store_.size(), 0);
  // The same touching tests, in the same arithmetic, as the force loop (contact_forces.cpp), so
  // the counts agree with the contacts the last force evaluation had.
  for (std::uint32_t i = 0; i + 1 < list_.row_start.size(); ++i)
    for (std::uint32_t k = list_.row_start[i]; k < list_.row_start[i + 1]; ++k)
      if (pair_entry_touching(i, k)) ++n[i], ++n[list_.nbr[k]];
  for (std::size_t k = 0; k < list_.wall_particle.size(); ++k)
    if (wall_entry_touching(k)) ++n[list_.wall_particle[k]];
  out.assign(store_.size(), 0);
  for (std::size_t k = 0; k < store_.size(); ++k) out[store_.source[k]] = std::uint16_t(std::min<std::uint32_t>(n[k], 65535));
}

std::size_t DemSolver::count_outside_domain() const {
  if (distributed_) return count_outside_over_ranks();
  return count_outside(store_, settings_.domain_lo, settings_.domain_hi);
}

DemStats DemSolver::stats() const {
  if (distributed_) {
    // This rank's share: the pairs in the rows of the particles it owns, the wall contacts of
    // those particles (sum them over ranks for the run's); the candidates are the run's.
    std::size_t pairs = 0, walls = 0;
    owned_contacts(pairs, walls);
    return {rebuilds_, sorts_,           global_candidates_, pairs,           list_.wall_particle.size(),
            walls,     rebuilds_for_[1], rebuilds_for_[2],   rebuilds_for_[3]};
  }
  return {rebuilds_,          sorts_,           list_.nbr.size(),     pair_contacts_,
          list_.wall_particle.size(), wall_contacts_, rebuilds_for_[1], rebuilds_for_[2],
          rebuilds_for_[3]};
}

}  // namespace vb::dem
