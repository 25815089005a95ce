// particles/dem: the Hertz-Mindlin DEM (components/particles) wired into a pipeline. It gathers
// the particle groups and wall sets that other components describe, reads gravity as a law of
// time (so the moving frame's oscillating gravity is evaluated at every DEM step's own time),
// and publishes the particles only at the ticks where some reader needs them. Per wall set it
// also publishes the wall velocity seen in the wall contacts (only when something reads it):
//   <writes>.wall_contacts.<set>.side_contacts / side_velocity_z: the active contacts with the
//     set's vertical walls (horizontal normal) and the mean z component of those walls' tangential
//     surface velocity at them (Method 4: the side walls sliding with delta'(t));
//   <writes>.wall_contacts.<set>.floor_contacts / floor_velocity_z: the same for its horizontal
//     walls (floor, top, plate) with their normal velocity (Methods 3-4: the plate).
// The velocities are those the last DEM step put into the contact forces; NaN with no contact.
// <writes>.contacts (particle_counts, only when something reads it): the particles and walls each
// particle touches, in particle order (probe/particle_snapshot's contact count).
#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "components/particles/dem/dem_solver.hpp"
#include "framework/config/diagnostics.hpp"
#include "framework/core/component.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb {
namespace {

const Choices<dem::TangentialDamping> kTangentialDamping{
    "particles/dem", "tangential_damping",
    {{"effective_mass", dem::TangentialDamping::effective_mass}, {"two_sevenths_mass", dem::TangentialDamping::two_sevenths_mass}}};

class DemComponent final : public Component {
 public:
  DemComponent(const std::string& name, const ConfigView& cfg)
      : name_(name), dt_(cfg.number("dt")), gravity_(input<VectorLawPtr>(cfg.string("gravity"))),
        wall_sets_(cfg.strings("walls")), output_(cfg.string("writes")), where_(cfg.location().str() + ": " + cfg.path()),
        particles_(output<ParticleSet>(output_)), kinetic_energy_(output<double>(output_ + ".kinetic_energy")),
        bed_height_(output<double>(output_ + ".bed_height")), outside_(output<double>(output_ + ".outside")),
        contacts_(output<ParticleCounts>(output_ + ".contacts")) {
    for (const auto& g : cfg.strings("groups")) groups_.push_back(input<ParticleGroup>(g));
    for (const auto& w : wall_sets_) walls_in_.push_back(input<WallSet>(w));
    for (const auto& set : wall_sets_)
      for (const char* q : kWallContactQuantities) wall_contacts_.push_back(output<double>(wall_contact_name(set, q)));
    // The coupling computes the gas force for the interval of this step (it runs at the start of
    // its own, longer step), and this step uses it: a same-step read (framework/core/ports.hpp).
    if (cfg.has("fluid_forces")) fluid_forces_ = input<ParticleForces>(cfg.string("fluid_forces"));
    const auto mats = cfg.child("materials");
    for (const auto& m : mats.keys()) {
      const auto c = mats.child(m);
      dem::Material mat;
      mat.density = c.number("density");
      mat.young = c.number("youngs_modulus");
      mat.poisson = c.number("poisson_ratio");
      mat.restitution_normal = c.number("restitution_normal");
      mat.restitution_tangential = c.number("restitution_tangential");
      mat.friction = c.number("friction");
      mat.rolling_friction = c.number("rolling_friction");
      material_names_.push_back(m);
      materials_.push_back(mat);
    }
    if (cfg.has("pairs")) {
      const auto pairs = cfg.child("pairs");
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto pc = pairs.item(i);
        const auto names = pc.strings("materials");
        PairSpec spec{names[0], names[1], {pc.number("restitution_normal"), pc.number("restitution_tangential"),
                                           pc.number("friction"), pc.number("rolling_friction")}, pc.location().str() + ": " + pc.path()};
        pairs_.push_back(spec);
      }
    }
    tangential_damping_ = cfg.choice("tangential_damping", kTangentialDamping);
    settings_.dt = dt_;
    const auto dom = cfg.child("domain");
    const auto lo = dom.numbers("lo"), hi = dom.numbers("hi");
    settings_.domain_lo = {lo[0], lo[1], lo[2]};
    settings_.domain_hi = {hi[0], hi[1], hi[2]};
    if (!(settings_.domain_hi.array() > settings_.domain_lo.array()).all()) dom.fail("hi", "every component must exceed 'lo'");
    settings_.skin = cfg.has("skin") ? cfg.number("skin") : -1.0;
    settings_.sort_interval = int(cfg.integer("sort_interval"));
    if (cfg.has("rank_grid")) {
      // Over MPI ranks: columns x rows of subdomains (the schema keeps them integers >= 1).
      const auto g = cfg.numbers("rank_grid");
      settings_.rank_grid = {int(g[0]), int(g[1])};
      if (parallel::size() > 1 && int(g[0] * g[1]) != parallel::size())
        cfg.fail("rank_grid", std::to_string(int(g[0])) + " x " + std::to_string(int(g[1])) +
                                  " subdomains for a run over " + std::to_string(parallel::size()) +
                                  " ranks: the product must be the rank count");
    }
    settings_.allow_large_dt = cfg.boolean("allow_large_dt");
    settings_.characteristic_speed = cfg.number("impact_speed");
    if (cfg.has("initial_overlap")) {
      const auto o = cfg.child("initial_overlap");
      settings_.max_initial_overlap = o.number("max_fraction");
      if (o.has("relax_time")) settings_.relax_time = o.number("relax_time");
      if (o.has("relax_max_speed")) settings_.relax_max_speed = o.number("relax_max_speed");
      if (settings_.relax_time > 0.0 && !(settings_.relax_max_speed > 0.0)) o.fail("relax_max_speed", "a relaxation (relax_time > 0) needs relax_max_speed > 0");
    }
    if (cfg.has("separating_wall")) separating_wall_ = cfg.string("separating_wall");
  }

  double period() const override { return dt_; }

  void setup(SetupContext& ctx) override {
    dem::MaterialTable table;
    table.set_tangential_damping(tangential_damping_);
    for (const auto& m : materials_) table.add(m);
    // Pair values that do not follow from the two materials (particle-particle vs particle-wall).
    for (const auto& p : pairs_) {
      auto index = [&](const std::string& n) {
        for (std::size_t i = 0; i < material_names_.size(); ++i)
          if (material_names_[i] == n) return std::uint16_t(i);
        throw ConfigError(p.where + ": material '" + n + "' is not defined; " + did_you_mean(n, material_names_));
      };
      table.set_pair(index(p.a), index(p.b), p.properties);
    }
    table.finalise();

    ParticleSet& p = *particles_;
    p = ParticleSet{};
    MotionLawPtr prescribed_law;
    Eigen::Vector3d prescribed_axis = Eigen::Vector3d::UnitZ();
    std::uint64_t next_id = 0;
    for (const auto& group : groups_) {
      const std::string& gname = group.name();
      const ParticleGroup& g = *group;
      const std::uint16_t mat = material_index(g.material, "particle group '" + gname + "'");
      if (g.prescribed) {
        if (prescribed_law && g.motion != prescribed_law)
          throw ConfigError(where_ + ": groups: prescribed groups follow different motion laws; one DEM supports one");
        prescribed_law = g.motion;
        prescribed_axis = g.motion_axis;
      }
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double r = 0.5 * g.diameter[i];
        p.position.push_back(g.position[i]);
        p.velocity.push_back(Eigen::Vector3d::Zero());
        p.angular_velocity.push_back(Eigen::Vector3d::Zero());
        p.force.push_back(Eigen::Vector3d::Zero());
        p.torque.push_back(Eigen::Vector3d::Zero());
        p.radius.push_back(r);
        p.mass.push_back(materials_[mat].density * 4.0 / 3.0 * std::numbers::pi * r * r * r);
        p.kind.push_back(std::uint8_t(g.prescribed ? ParticleKind::prescribed : ParticleKind::free));
        p.material.push_back(mat);
        p.id.push_back(next_id++);
      }
    }
    p.n_owned = p.position.size();
    if (p.n_owned == 0) throw ConfigError(where_ + ": groups: the particle groups hold no particles");

    // Only a DEM that a separating wall cuts off from its prescribed particles may drop them from
    // the contact search (docs/CASE.md: the plate above the distributor).
    int separating = -1;
    int index = 0;
    for (const auto& wall_set : walls_in_) {
      const std::string& wname = wall_set.name();
      for (const WallSpec& w : wall_set->walls) {
        dem::Wall wall(w.point, w.normal, material_index(w.material, "wall '" + w.name + "'"), wname + "." + w.name);
        if (w.motion) wall.moving(w.motion, w.motion_axis);
        walls_.push_back(wall);
        wall_set_of_.push_back(std::size_t(&wall_set - walls_in_.data()));
        if (!separating_wall_.empty() && (wname == separating_wall_ || wname + "." + w.name == separating_wall_))
          separating = index;
        ++index;
      }
    }
    if (!separating_wall_.empty() && separating < 0)
      throw ConfigError(where_ + ": separating_wall: no wall named '" + separating_wall_ + "' among " + [&] {
        std::string s;
        for (const auto& w : walls_) s += (s.empty() ? "" : ", ") + w.name();
        return s;
      }());
    settings_.exclude_prescribed_from_search = separating >= 0;
    settings_.separating_wall = separating;

    solver_ = std::make_unique<dem::DemSolver>(settings_, table);
    for (const auto& w : walls_) solver_->add_wall(w);
    const VectorLawPtr gravity = *gravity_;
    solver_->set_gravity([gravity](double t) { return gravity->at(t); });
    if (prescribed_law) solver_->set_prescribed_motion({prescribed_law, prescribed_axis});
    try {
      // Set up from the initial packing at t = 0 even when restarting: the checkpoint replaces
      // the state afterwards, and the packing only fits the walls where they stood at t = 0
      // (a moving plate has left it behind by the restart time).
      solver_->initialise(p, 0.0);
    } catch (const RunError& e) {
      throw ConfigError(where_ + ": " + e.what());
    }
    spdlog::info("{}: {} particles ({} prescribed), {} walls; {}", name_, p.n_owned,
                 std::count(p.kind.begin(), p.kind.end(), std::uint8_t(ParticleKind::prescribed)), walls_.size(),
                 solver_->time_step_report().message);
    publish_ticks_ = 0;
    for (const auto& w : writes()) publish_ticks_ = std::gcd(publish_ticks_, ctx.read_interval_ticks(w.name));
    wall_contacts_read_ = false;
    for (const auto& out : wall_contacts_) wall_contacts_read_ = wall_contacts_read_ || ctx.read_interval(out) > 0;
    // Over ranks, where every reader of the particles takes only its rank's share (the coupling),
    // each rank writes its own share in place; the whole set is gathered only at the ticks a
    // measure taken from it is read (the energy, the bed height, the wall contacts: computed from
    // the whole set, in one order on any rank count).
    share_only_ = parallel::size() > 1 && ctx.only_rank_shares_read(particles_);
    whole_ticks_ = 1;
    if (share_only_) {
      whole_ticks_ = std::gcd(ctx.read_interval(kinetic_energy_), ctx.read_interval(bed_height_));
      for (const auto& out : wall_contacts_) whole_ticks_ = std::gcd(whole_ticks_, ctx.read_interval(out));
    }
    contacts_read_ = ctx.read_interval(contacts_) > 0;
    publish();
  }

  void advance(const StepInfo& step) override {
    // The fluid forces change once per coupling step: take them when they are new (the store
    // keeps them through sorts, migrations and checkpoints).
    if (fluid_forces_.declared() && fluid_forces_->force.size() == particles_->n_owned &&
        (fluid_forces_->version == 0 || fluid_forces_->version != forces_taken_)) {
      solver_->set_external_forces(fluid_forces_->force);
      forces_taken_ = fluid_forces_->version;
    }
    solver_->step();
    if (publish_ticks_ > 0 && step.tick % publish_ticks_ == 0)
      publish(!share_only_ || (whole_ticks_ > 0 && step.tick % whole_ticks_ == 0));
  }
  void finish() override { publish(); }

  void save_state(StateArchive& a) const override { solver_->save_state(a); }
  void load_state(const StateArchive& a) override {
    solver_->load_state(a);
    forces_taken_ = 0;  // the writer's count starts again too: take its next forces
    steps_before_ = solver_->steps_done();  // a resumed run times only its own steps
    publish();
  }
  std::string performance_note(double seconds) const override {
    if (!solver_ || seconds <= 0) return {};
    const auto& t = solver_->timings();
    char buf[200];
    // Free particles only, as the benchmarks count: prescribed ones are placed, not integrated.
    std::snprintf(buf, sizeof buf, "%.3g particle-steps/s; contacts %.0f%%, neighbours %.0f%%, integrate %.0f%%, walls %.0f%%",
                  double(solver_->free_particles()) * double(solver_->steps_done() - steps_before_) / seconds,
                  100 * t.contacts / seconds, 100 * t.neighbour / seconds, 100 * t.integrate / seconds,
                  100 * t.walls / seconds);
    if (solver_->ranks() > 1) {
      // Over ranks (this rank's line): its slab's particles, the ghosts it holds, the cut moves.
      char more[256];
      std::snprintf(more, sizeof more,
                    "; rank %d of %d: %zu owned, %zu ghosts, cuts moved %lld times; %lld rebuilds, redistribution %.0f%%, "
                    "ghost exchange %.0f%%",
                    solver_->rank(), solver_->ranks(), solver_->free_particles(), solver_->ghost_particles(),
                    (long long)solver_->rebalances(), (long long)solver_->stats().rebuilds, 100 * t.redistribute / seconds,
                    100 * t.exchange / seconds);
      return std::string(buf) + more;
    }
    return buf;
  }

  // The DEM reads only the fluid forces of the particles its rank owns.
  bool takes_rank_share(const std::string& data) const override {
    return fluid_forces_.declared() && data == fluid_forces_.name();
  }

 private:
  std::uint16_t material_index(const std::string& name, const std::string& user) const {
    for (std::size_t i = 0; i < material_names_.size(); ++i)
      if (material_names_[i] == name) return std::uint16_t(i);
    throw ConfigError(where_ + ".materials: " + user + " uses material '" + name + "', which is not defined; " +
                      did_you_mean(name, material_names_));
  }

  void publish(bool whole = true) {
    solver_->copy_to(*particles_, whole);
    if (whole) {
      // The measures taken from the whole set (over ranks only at the ticks they are read).
      const ParticleSet& p = *particles_;
      double ke = 0.0, top = -1e300;
      for (std::size_t i = 0; i < p.n_owned; ++i) {
        if (p.kind[i] != std::uint8_t(ParticleKind::free)) continue;
        ke += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
        top = std::max(top, p.position[i].z() + p.radius[i]);
      }
      *kinetic_energy_ = ke;
      *bed_height_ = top;
      if (wall_contacts_read_) publish_wall_contacts();
    }
    *outside_ = double(solver_->count_outside_domain());
    if (contacts_read_) solver_->count_contacts(contacts_->count);
  }

  // The free particles touching each wall now, with the wall state the last step's contact forces
  // used (DemSolver::wall_states); O(particles x walls), so only done when something reads it.
  void publish_wall_contacts() {
    const ParticleSet& p = *particles_;
    const auto& states = solver_->wall_states();
    const auto& walls = solver_->walls();
    struct Sums {
      double side_n = 0, side_v = 0, floor_n = 0, floor_v = 0;
    };
    std::vector<Sums> sums(wall_sets_.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const bool side = std::abs(states[w].normal.z()) < 0.5;
      const double v = side ? dem::Wall::tangential_velocity(states[w]).z() : states[w].velocity.z();
      std::size_t n = 0;
      for (std::size_t i = 0; i < p.n_owned; ++i)
        if (p.kind[i] == std::uint8_t(ParticleKind::free) && walls[w].touches(p.position[i], p.radius[i], states[w])) ++n;
      Sums& s = sums[wall_set_of_[w]];
      (side ? s.side_n : s.floor_n) += double(n);
      (side ? s.side_v : s.floor_v) += double(n) * v;  // every contact of a plane wall sees the same velocity
    }
    // wall_contacts_ holds, per set, the quantities in the order of kWallContactQuantities.
    for (std::size_t k = 0; k < wall_sets_.size(); ++k) {
      const Sums& s = sums[k];
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const Output<double>* q = &wall_contacts_[4 * k];
      *q[0] = s.side_n;
      *q[1] = s.side_n > 0 ? s.side_v / s.side_n : nan;
      *q[2] = s.floor_n;
      *q[3] = s.floor_n > 0 ? s.floor_v / s.floor_n : nan;
    }
  }
  static constexpr const char* kWallContactQuantities[] = {"side_contacts", "side_velocity_z", "floor_contacts",
                                                           "floor_velocity_z"};
  std::string wall_contact_name(const std::string& set, const char* quantity) const {
    return output_ + ".wall_contacts." + set + "." + quantity;
  }

  std::string name_;
  double dt_;
  Input<VectorLawPtr> gravity_;
  std::vector<Input<ParticleGroup>> groups_;
  std::vector<Input<WallSet>> walls_in_;
  std::vector<std::string> wall_sets_;
  std::string output_, where_, separating_wall_;
  Output<ParticleSet> particles_;
  Output<double> kinetic_energy_, bed_height_, outside_;
  Output<ParticleCounts> contacts_;
  std::vector<Output<double>> wall_contacts_;
  Input<ParticleForces> fluid_forces_;
  std::uint64_t forces_taken_ = 0;  // the fluid_forces version last given to the solver
  std::vector<std::string> material_names_;
  std::vector<dem::Material> materials_;
  struct PairSpec {
    std::string a, b;
    dem::PairProperties properties;
    std::string where;
  };
  std::vector<PairSpec> pairs_;
  dem::DemSettings settings_;
  dem::TangentialDamping tangential_damping_ = dem::TangentialDamping::effective_mass;
  std::vector<dem::Wall> walls_;
  std::vector<std::size_t> wall_set_of_;  // index into wall_sets_ of each wall
  bool wall_contacts_read_ = false;
  bool contacts_read_ = false;
  std::unique_ptr<dem::DemSolver> solver_;
  std::int64_t steps_before_ = 0;  // steps restored from a checkpoint (not timed by this process)
  std::int64_t publish_ticks_ = 0;
  bool share_only_ = false;       // over ranks: publish this rank's share between whole ticks
  std::int64_t whole_ticks_ = 1;  // ticks between publishes of the whole set (0: never read)
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(DemComponent, "particles/dem", "Hertz-Mindlin DEM of spheres, walls and prescribed particles");
}  // namespace vb
