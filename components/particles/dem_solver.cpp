#include "components/particles/dem_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "components/particles/diagnostics.hpp"
#include "components/particles/integrator.hpp"
#include "components/particles/spatial_sort.hpp"
#include "framework/core/errors.hpp"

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
  materials_.finalise();
  rolling_ = materials_.any_rolling_friction();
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
                     ps.mass[i], ps.material[i], 0};
    store_.inv_mass[k] = 1.0 / ps.mass[i];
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

  if (n_free > 0) {
    std::vector<int> pm(used_materials.begin(), used_materials.end()), wm;
    for (const Wall& w : walls_) wm.push_back(w.material());
    dt_report_ = check_time_step(materials_, pm, wm, rmin, mmin, settings_.dt,
                                 settings_.characteristic_speed, settings_.allow_large_dt);
  }
  skin_ = settings_.skin >= 0.0 ? settings_.skin : 0.2 * std::max(rmax, 1e-300);
  t0_ = t0;
  steps_ = 0;
  rebuilds_ = sorts_ = rebuilds_since_sort_ = 0;
  finish_setup();
  rebuild(true);
  compute_forces(t0, 0.0);
  initialised_ = true;
}

void DemSolver::finish_setup() {
  double rmax = 0.0;
  for (const PosRad& p : store_.pos) rmax = std::max(rmax, p.r);
  grid_ = CellGrid(settings_.domain_lo, settings_.domain_hi, 2.0 * rmax + skin_);
  wall_now_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(time());
  if (settings_.exclude_prescribed_from_search &&
      (settings_.separating_wall < 0 || std::size_t(settings_.separating_wall) >= walls_.size()))
    throw ConfigError("DEM: excluding prescribed particles from the neighbour search needs the index of the "
                      "wall that separates them from the free particles (separating_wall)");
}

void DemSolver::rebuild(bool sort) {
  std::vector<std::uint32_t> renumber;
  if (sort) {
    const std::vector<std::uint32_t> order = spatial_order(store_, grid_);
    store_.permute(order);
    renumber.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) renumber[order[k]] = std::uint32_t(k);
    ++sorts_;
    rebuilds_since_sort_ = 0;
  } else {
    ++rebuilds_since_sort_;
  }
  list_.threads = thread_count();
  list_.rebuild(store_, grid_, skin_, !settings_.exclude_prescribed_from_search, walls_, wall_now_, renumber);
  wall_built_ = wall_now_;
  t_built_ = time();
  prescribed_built_ = prescribed_.law->at(t_built_);
  ++rebuilds_;
  if (settings_.exclude_prescribed_from_search) check_separation();
}

void DemSolver::check_separation() const {
  const Wall& plate = walls_[settings_.separating_wall];
  const WallState& s = wall_now_[settings_.separating_wall];
  for (std::size_t k = 0; k < store_.size(); ++k) {
    const PosRad& p = store_.pos[k];
    const double d = plate.distance({p.x, p.y, p.z}, s);
    const bool prescribed = k >= store_.n_free;
    if (prescribed ? d + p.r > 0.0 : d < 0.0) {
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

bool DemSolver::rebuild_needed(double max_free_d2) const {
  // A pair left out of the list was at least `skin` apart at the build; its gap can close by at
  // most the sum of both sides' displacements since.
  const double d = std::sqrt(max_free_d2);
  if (2.0 * d > skin_) return true;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (walls_[w].is_moving() && d + walls_[w].approach_bound(wall_built_[w], wall_now_[w]) > skin_) return true;
  if (!settings_.exclude_prescribed_from_search && store_.size() > store_.n_free) {
    const double p = std::abs(prescribed_.law->at(time()).displacement - prescribed_built_.displacement);
    if (d + p > skin_) return true;
  }
  return false;
}

void DemSolver::compute_forces(double t, double history_dt) {
  const int nt = thread_count();
  if (nt != list_.threads) list_.partition(nt);
  reset_forces(store_, gravity_(t), nt);
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(t);
  const ContactContext ctx{materials_.pair_table(), int(materials_.size()), history_dt, rolling_};
  pair_contacts_ = add_pair_forces(store_, list_, ctx, spill_);
  wall_contacts_ = add_wall_forces(store_, list_, walls_, wall_now_, ctx);
  if (settings_.check_finite)
    if (auto bad = find_non_finite(store_)) throw_non_finite(store_, *bad, t);
}

void DemSolver::step() {
  if (!initialised_) throw RunError("DEM: step() before initialise() or load_state()");
  const int nt = thread_count();
  if (nt != list_.threads) list_.partition(nt);
  const double dt = settings_.dt;
  const double t = t0_ + double(steps_ + 1) * dt;

  const double t_half = t - 0.5 * dt;  // the contacts' velocity time level (integrator.hpp)

  const Clock::time_point c0 = Clock::now();
  const double d2 = verlet_first_half(store_, list_.built_at, dt, gravity_(t), nt);
  if (store_.size() > store_.n_free)
    set_prescribed(store_, prescribed_.law->at(t).displacement, prescribed_.law->at(t_half).velocity,
                   prescribed_.axis, nt);
  ++steps_;  // time() is now t
  const Clock::time_point c1 = Clock::now();

  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(t, t_half);
  if (rebuild_needed(d2)) {
    const bool sort = settings_.sort_interval > 0 && rebuilds_since_sort_ + 1 >= settings_.sort_interval;
    rebuild(sort);
  }
  const Clock::time_point c2 = Clock::now();

  const ContactContext ctx{materials_.pair_table(), int(materials_.size()), dt, rolling_};
  pair_contacts_ = add_pair_forces(store_, list_, ctx, spill_);
  const Clock::time_point c3 = Clock::now();
  wall_contacts_ = add_wall_forces(store_, list_, walls_, wall_now_, ctx);
  const Clock::time_point c4 = Clock::now();

  const bool finite = verlet_second_half(store_, dt, nt);
  if (settings_.check_finite && !finite) {
    if (auto bad = find_non_finite(store_)) throw_non_finite(store_, *bad, t);
  }
  const Clock::time_point c5 = Clock::now();
  timings_.integrate += seconds(c0, c1) + seconds(c4, c5);
  timings_.neighbour += seconds(c1, c2);
  timings_.contacts += seconds(c2, c3);
  timings_.walls += seconds(c3, c4);
}

void DemSolver::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void DemSolver::force_rebuild(bool sort) {
  if (!initialised_) throw RunError("DEM: force_rebuild() before initialise()");
  rebuild(sort);
}

void DemSolver::set_external_forces(const std::vector<Eigen::Vector3d>& f) {
  if (f.size() != store_.size())
    throw RunError("DEM: " + std::to_string(f.size()) + " external forces for " + std::to_string(store_.size()) + " particles");
  for (std::size_t k = 0; k < store_.n_free; ++k) store_.external[k] = f[store_.source[k]];
}

void DemSolver::copy_to(ParticleSet& ps) const {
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
      ps.velocity[i] = {v.vx, v.vy, v.vz};
      ps.angular_velocity[i] = {v.wx, v.wy, v.wz};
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

std::size_t DemSolver::count_outside_domain() const {
  return count_outside(store_, settings_.domain_lo, settings_.domain_hi);
}

DemStats DemSolver::stats() const {
  return {rebuilds_, sorts_, list_.nbr.size(), pair_contacts_, list_.wall_particle.size(), wall_contacts_};
}

}  // namespace vb::dem
