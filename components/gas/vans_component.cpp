// gas/vans: the compressible volume-averaged Navier-Stokes solver (components/gas, paper eqs.
// 1-11) as a pipeline component. It reads the inlet velocity and gravity as laws of time (so the
// moving frame's oscillating gravity reaches the gas as it reaches the particles), the void
// fraction and the interphase exchange from the coupling, and publishes its fields.
#include <spdlog/spdlog.h>

#include "components/gas/gas_view.hpp"
#include "framework/core/component.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb {
namespace {

const Choices<gas::SideWall> kSideWalls{"gas/vans",
                                        {"x_walls", "y_walls"},
                                        {{"no_slip", gas::SideWall::no_slip},
                                         {"free_slip", gas::SideWall::free_slip},
                                         {"periodic", gas::SideWall::periodic}}};
const Choices<gas::ConvectionScheme> kConvectionSchemes{"gas/vans", "solver.convection",
                                                        {{"smart", gas::ConvectionScheme::smart},
                                                         {"van_leer", gas::ConvectionScheme::van_leer},
                                                         {"minmod", gas::ConvectionScheme::minmod},
                                                         {"upwind", gas::ConvectionScheme::upwind}}};
const Choices<gas::GasDecomposition> kDecompositions{"gas/vans", "solver.decomposition",
                                                     {{"none", gas::GasDecomposition::none},
                                                      {"z_slabs", gas::GasDecomposition::z_slabs},
                                                      {"x_slabs", gas::GasDecomposition::x_slabs},
                                                      {"boxes", gas::GasDecomposition::boxes}}};
const Choices<gas::MomentumSolverKind> kMomentumSolvers{"gas/vans", "solver.momentum_solver",
                                                        {{"jacobi_bicgstab", gas::MomentumSolverKind::jacobi_bicgstab},
                                                         {"hypre_bicgstab", gas::MomentumSolverKind::hypre_bicgstab}}};
const Choices<gas::PressureSolverKind> kPressureSolvers{"gas/vans", "solver.pressure_solver",
                                                        {{"multigrid", gas::PressureSolverKind::multigrid},
                                                         {"pfmg", gas::PressureSolverKind::pfmg}}};

class VansComponent final : public Component {
 public:
  VansComponent(const std::string& name, const ConfigView& cfg)
      : name_(name), dt_(cfg.number("dt")), inlet_(input<VectorLawPtr>(cfg.string("inlet"))),
        gravity_(input<VectorLawPtr>(cfg.string("gravity"))),
        // The coupling offers the void fraction and the reaction for this step's interval.
        eps_in_(input_named_by<GridField>(cfg, "void_fraction")),
        exchange_in_(input_named_by<gas::InterphaseExchange>(cfg, "exchange")),
        wall_motion_(input_named_by<MotionLawPtr>(cfg, "wall_motion")), where_(cfg.location().str() + ": " + cfg.path()),
        view_(output<GasView>(name)), pressure_(output<GridField>(name + ".pressure")),
        void_fraction_out_(output<GridField>(name + ".void_fraction")), velocity_(output<GridField>(name + ".velocity")),
        mass_(output<double>(name + ".mass")), iterations_out_(output<double>(name + ".iterations")) {
    parallel::replicate_over_ranks(cfg);
    const auto g = cfg.child("grid");
    const auto lo = g.numbers("lo"), hi = g.numbers("hi"), n = g.numbers("cells");
    for (int a = 0; a < 3; ++a) {
      if (!(hi[a] > lo[a])) g.fail("hi", "every component must exceed 'lo'");
      if (n[a] < 1 || n[a] != std::floor(n[a])) g.fail("cells", "cell counts must be positive integers");
      config_.grid.origin[a] = lo[a];
      config_.grid.cells[a] = int(n[a]);
      config_.grid.spacing[a] = (hi[a] - lo[a]) / n[a];
    }
    if (g.has("cell_size")) {
      // The paper's grid is given by its cell size: it must divide the domain.
      const double h = g.number("cell_size");
      for (int a = 0; a < 3; ++a) {
        const double k = (hi[a] - lo[a]) / h;
        char what[200];
        if (std::abs(k - std::round(k)) > 1e-9 * k) {
          std::snprintf(what, sizeof what, "%g m does not divide the domain along %c (%g m = %.4g cells); pick a divisor of it",
                        h, "xyz"[a], hi[a] - lo[a], k);
          g.fail("cell_size", what);
        }
        if (std::round(k) != n[a]) {
          std::snprintf(what, sizeof what, "%g m gives %d cells along %c, but cells says %d", h, int(std::round(k)), "xyz"[a], int(n[a]));
          g.fail("cell_size", what);
        }
      }
    }
    config_.gas.molar_mass = cfg.number("molar_mass");
    config_.gas.temperature = cfg.number("temperature");
    config_.gas.viscosity = cfg.number("viscosity");
    config_.boundaries.outlet_pressure = cfg.number("outlet_pressure");
    config_.boundaries.x_walls = cfg.choice("x_walls", kSideWalls);
    config_.boundaries.y_walls = cfg.choice("y_walls", kSideWalls);
    const auto s = cfg.child("solver");
    config_.solver.convection = s.choice("convection", kConvectionSchemes);
    config_.solver.pressure_solver.kind = s.choice("pressure_solver", kPressureSolvers);
    config_.solver.momentum_solver.kind = s.choice("momentum_solver", kMomentumSolvers);
    config_.solver.decomposition = s.choice("decomposition", kDecompositions);
    using gas::GasDecomposition;
    const GasDecomposition dec = config_.solver.decomposition;
    if (s.has("rank_grid")) {
      // [columns along x, rows along z] of the boxes (the schema keeps them integers >= 1).
      if (dec != GasDecomposition::boxes) s.fail("rank_grid", "rank_grid shapes the boxes: set solver.decomposition: boxes");
      const auto g = s.numbers("rank_grid");
      config_.solver.rank_grid = {int(g[0]), int(g[1])};
      if (parallel::size() > 1 && int(g[0] * g[1]) != parallel::size())
        s.fail("rank_grid", std::to_string(int(g[0])) + " x " + std::to_string(int(g[1])) + " boxes for a run over " +
                                std::to_string(parallel::size()) + " ranks: the product must be the rank count");
      if (int(g[0]) > config_.grid.cells[0] || int(g[1]) > config_.grid.cells[2])
        s.fail("rank_grid", "more boxes than cells along x or z (" + std::to_string(config_.grid.cells[0]) + " x " +
                                std::to_string(config_.grid.cells[2]) + ")");
    }
    if (dec != GasDecomposition::none) {
      const char* key = dec == GasDecomposition::x_slabs ? "x_slabs" : dec == GasDecomposition::z_slabs ? "z_slabs" : "boxes";
      if (config_.solver.pressure_solver.kind != gas::PressureSolverKind::pfmg)
        s.fail("decomposition", std::string(key) + " solves the pressure with hypre's PFMG over the ranks: set solver.pressure_solver: pfmg");
      const bool periodic_x = config_.boundaries.x_walls == gas::SideWall::periodic;
      if (periodic_x && (dec == GasDecomposition::x_slabs || config_.solver.rank_grid[0] > 1))
        s.fail(dec == GasDecomposition::x_slabs ? "decomposition" : "rank_grid",
               std::string(key) + " cannot cut a periodic x axis (x_walls: periodic): use z_slabs or one column");
      const int P = parallel::size();
      const std::array<int, 2> shape =
          gas::decomposition_grid(config_.solver, config_.grid.cells[0], config_.grid.cells[2], P, periodic_x);
      static bool said = false;  // once, though `run` builds the components twice (check, then run)
      if (P > 1 && parallel::is_root() && !said) {
        said = true;
        if (dec == GasDecomposition::boxes)
          spdlog::info("{}: the gas is split over {} of the {} ranks in {} x {} boxes along x and z (solver.decomposition: boxes)",
                       name_, shape[0] * shape[1], P, shape[0], shape[1]);
        else
          spdlog::info("{}: the gas is split over {} of the {} ranks in slabs along {} (solver.decomposition: {})", name_,
                       shape[0] * shape[1], P, dec == GasDecomposition::x_slabs ? "x" : "z", key);
      }
    }
    config_.solver.threads = int(s.integer("threads"));
    config_.solver.max_iterations = int(s.integer("max_iterations"));
    config_.solver.mass_tolerance = s.number("mass_tolerance");
    config_.solver.momentum_tolerance = s.number("momentum_tolerance");
    config_.solver.dt_min = s.number("dt_min");
    config_.solver.dt_max = dt_;
  }
  double period() const override { return dt_; }
  void setup(SetupContext& ctx) override {
    const VectorLawPtr inlet = *inlet_;
    const VectorLawPtr gravity = *gravity_;
    config_.boundaries.inlet_superficial_velocity = [inlet](double t) { return inlet->at(t).z(); };
    config_.gravity = [gravity](double t) { return gravity->at(t); };
    if (wall_motion_.declared()) {
      const MotionLawPtr wall = *wall_motion_;
      config_.boundaries.wall_velocity_z = [wall](double t) { return wall->at(t).velocity; };
    }
    solver_ = std::make_unique<gas::GasSolver>(config_);
    if (eps_in_.declared() && !eps_in_->values.empty()) copy_void_fraction();
    restarting_ = ctx.restarting;
    solver_->initialise(ctx.restarting ? ctx.restart_time : 0.0);
    solver_->commit_void_fraction_history();
    GasView& view = *view_;
    view.fields = &solver_->fields();
    view.layout = &solver_->layout();
    view.properties = config_.gas;
    view.wall_velocity_z = config_.boundaries.wall_velocity_z;
    view.boxes = solver_->rank_boxes();
    view.windows = solver_->rank_windows();
    if (view.windows)
      view.read_boxes = [this](const void* reader, const std::vector<std::array<int, 4>>& b) { solver_->read_boxes(reader, b); };
    publish_ticks_ = std::gcd(std::gcd(ctx.read_interval(pressure_), ctx.read_interval(void_fraction_out_)),
                              std::gcd(ctx.read_interval(velocity_), ctx.read_interval(mass_)));
    // The ticks after which something reads the whole gas: the published copies' readers and
    // those of the view that do not read only near their rank's particles (point monitors).
    whole_ticks_ = std::gcd(publish_ticks_, ctx.whole_read_interval(view_));
    publish();
  }
  // The void fraction of the initial packing is there once the coupling is set up (after the
  // gas, whose grid it deposits on): start from it, with hydrostatic pressure and plug flow
  // through the packing, so the coupling's first force already sees the gas of the packed bed.
  void start() override {
    if (!eps_in_.declared() || eps_in_->values.empty() || restarting_) return;
    copy_void_fraction();
    solver_->initialise(0.0);
    solver_->commit_void_fraction_history();
    history_set_ = true;
    publish();
  }
  void advance(const StepInfo& step) override {
    if (eps_in_.declared() && !eps_in_->values.empty()) {
      copy_void_fraction();
      // The coupling deposits the packing only once the gas has published its grid, so at the
      // first step the gas starts again from the real packing: hydrostatic pressure and plug
      // flow through it, and no spurious d(eps)/dt from eps = 1.
      if (!history_set_) {
        if (!restarting_) solver_->initialise(step.t_begin);
        solver_->commit_void_fraction_history();
      }
      history_set_ = true;
    }
    if (exchange_in_.declared() && !exchange_in_->coefficient[0].values.empty()) solver_->exchange() = *exchange_in_;
    // Whole at the end of a step after which something reads the whole gas before the next one:
    // a multiple of whole_ticks_ in [tick, tick + period) where the gas trails its readers, in
    // (tick_begin, tick] where it leads them; both, so as not to depend on the schedule.
    const std::int64_t period = step.tick - step.tick_begin;
    const bool whole = whole_ticks_ > 0 && (step.tick_begin + whole_ticks_) / whole_ticks_ * whole_ticks_ < step.tick + period;
    solver_->set_whole_at_end(whole);
    const auto report = solver_->advance(step.t_begin, step.t_end);
    iterations_ += report.steps;
    assemble_s_ += report.timings.assemble_s;
    ++calls_;
    outer_ += report.iterations;
    rejected_ += report.rejected;
    pressure_iterations_ += report.pressure_iterations;
    pressure_solves_ += report.pressure_solves;
    solve_s_ += report.timings.solve_s;
    if (publish_ticks_ > 0 && step.tick % publish_ticks_ == 0) publish();
  }
  // Split over ranks, a step reads the void fraction only on its rank's window (and makes it whole
  // at its end): the coupling need not sum the solid volume onto every rank.
  bool takes_rank_share(const std::string& data) const override {
    return eps_in_.declared() && data == eps_in_.name() && parallel::size() > 1 &&
           config_.solver.decomposition != gas::GasDecomposition::none;
  }
  // Everything the solver carries between steps, so a restart continues bitwise (issue 6).
  void save_state(StateArchive& a) const override {
    solver_->make_whole();  // every rank saves: the fields whole for the file (collective)
    solver_->save_state(a);
    a.put_int("vans.history_set", history_set_ ? 1 : 0);
    a.put_int("vans.steps", iterations_);
  }
  void load_state(const StateArchive& a) override {
    solver_->load_state(a);
    history_set_ = a.integer("vans.history_set") != 0;
    iterations_ = a.integer("vans.steps");
    publish();
  }
  std::string performance_note(double seconds) const override {
    // The counts say why a step costs what it does: outer iterations per step (the tolerances),
    // Krylov iterations per pressure solve (the pressure solver), rejected tries (dt too long).
    char buf[256];
    const double per_call = calls_ > 0 ? 1.0 / double(calls_) : 0.0;
    std::snprintf(buf, sizeof buf,
                  "assembly %.0f%%, linear solve %.0f%%; %.2f outer iterations per step, %.1f pressure iterations "
                  "per solve, %lld rejected",
                  seconds > 0 ? 100 * assemble_s_ / seconds : 0.0, seconds > 0 ? 100 * solve_s_ / seconds : 0.0,
                  double(outer_) * per_call,
                  pressure_solves_ > 0 ? double(pressure_iterations_) / double(pressure_solves_) : 0.0,
                  static_cast<long long>(rejected_));
    std::string note = buf;
    if (const auto ends = solver_->step_ends(); ends[1] > 0)
      note += fmt::format("; {} of {} steps ended with the fields whole, the others on the ranks' windows and read boxes",
                          ends[0], ends[0] + ends[1]);
    return note;
  }

 private:
  void copy_void_fraction() {
    GridField& eps = solver_->void_fraction();
    const auto& g = eps.grid;
    if (eps_in_->grid.cells != g.cells)
      throw RunError(where_ + ": void fraction field '" + eps_in_.name() + "' is on a different grid than the gas");
    for (int k = 0; k < g.cells[2]; ++k)
      for (int j = 0; j < g.cells[1]; ++j)
        for (int i = 0; i < g.cells[0]; ++i) eps(i, j, k) = (*eps_in_)(i, j, k);
  }
  // Cell-centred copies for probes and snapshots, made only when something reads them.
  void publish() {
    const gas::GasFields& f = solver_->fields();
    *pressure_ = f.pressure;
    *void_fraction_out_ = f.void_fraction;
    GridField& u = *velocity_;
    u.allocate(f.pressure.grid, 3);
    u.units = "m/s";
    const auto& g = f.pressure.grid;
    for (int k = 0; k < g.cells[2]; ++k)
      for (int j = 0; j < g.cells[1]; ++j)
        for (int i = 0; i < g.cells[0]; ++i) {
          // Face n along a sits at n h_a: cell i lies between faces i and i + 1.
          u(i, j, k, 0) = 0.5 * (f.velocity[0](i, j, k) + f.velocity[0](i + 1, j, k));
          u(i, j, k, 1) = 0.5 * (f.velocity[1](i, j, k) + f.velocity[1](i, j + 1, k));
          u(i, j, k, 2) = 0.5 * (f.velocity[2](i, j, k) + f.velocity[2](i, j, k + 1));
        }
    *mass_ = solver_->gas_mass();
    *iterations_out_ = double(iterations_);
  }

  std::string name_;
  double dt_;
  Input<VectorLawPtr> inlet_, gravity_;
  Input<GridField> eps_in_;
  Input<gas::InterphaseExchange> exchange_in_;
  Input<MotionLawPtr> wall_motion_;
  std::string where_;
  Output<GasView> view_;
  Output<GridField> pressure_, void_fraction_out_, velocity_;
  Output<double> mass_, iterations_out_;
  gas::GasConfig config_;
  std::unique_ptr<gas::GasSolver> solver_;
  std::int64_t publish_ticks_ = 0, iterations_ = 0, whole_ticks_ = 0;
  double assemble_s_ = 0, solve_s_ = 0;
  std::int64_t calls_ = 0, outer_ = 0, rejected_ = 0, pressure_iterations_ = 0, pressure_solves_ = 0;
  bool history_set_ = false, restarting_ = false;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(VansComponent, "gas/vans", "compressible volume-averaged Navier-Stokes gas on a staggered grid");
}  // namespace vb
