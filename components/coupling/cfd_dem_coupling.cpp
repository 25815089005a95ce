// coupling/cfd_dem: the two-way coupling of the gas and the particles (paper eqs. 2, 8-11).
//
// Scheme (explicit coupling with sub-cycling). Its step over [t_b, t_e] reads the gas and the
// particles as they were at t_b (both lagged reads) and writes the fluid force
// F = -V_p grad p + V_p beta (u_g - u_p) that acts over [t_b, t_e]; the DEM, which reads it in the
// same step, adds it at each of its steps in that interval. Because the DEM's steps are shorter,
// the scheduler runs this step at the start of its interval (framework/scheduler/schedule.hpp),
// so the first DEM step of a run already has its fluid force.
//  - dt = the gas step: the force of t_n is computed once and held over the DEM sub-steps of
//    [t_n, t_n+1], as in the reference case (MFiX explicit coupling); the gas step over the same
//    interval gets the matching reaction.
//  - dt = the DEM step: the force is recomputed at every sub-step with the particles of that
//    sub-step's start, and the reaction of every sub-step is accumulated, weighted by its length
//    (gas::DragAccumulator); the gas step over the interval gets the time average.
// Either way the reaction is implicit in u_g, and the void fraction for the gas step over
// [t_n, t_n+1] is deposited from the particles at t_n.
// The distributor's particles take part like any other: they act on the gas only through void
// fraction and drag (docs/CASE.md); their forces are not used by the DEM, which never integrates them.
#include <mpi.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/rank_sums.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_view.hpp"
#include "framework/core/component.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb {
namespace {

const Choices<gas::DragLaw> kDragLaws{"coupling/cfd_dem", "drag_law",
                                      {{"gidaspow", gas::DragLaw::gidaspow},
                                       {"wen_yu", gas::DragLaw::wen_yu},
                                       {"di_felice", gas::DragLaw::di_felice},
                                       {"beetstra", gas::DragLaw::beetstra}}};
const Choices<gas::NearWallInterpolation> kNearWalls{"coupling/cfd_dem", "near_walls",
                                                     {{"nearest_interior", gas::NearWallInterpolation::nearest_interior},
                                                      {"to_wall", gas::NearWallInterpolation::to_wall}}};
const Choices<gas::VoidFractionMethod> kVoidFractionMethods{
    "coupling/cfd_dem", "void_fraction_method.method",
    {{"divided_particle_volume", gas::VoidFractionMethod::divided_particle_volume},
     {"centroid", gas::VoidFractionMethod::centroid}}};

// Gas-to-particle weights: trilinear over the cell, or the reference case files' square filter
// (MFiX SQUARE_DPVM: the cell value except within half the filter width of a face).
enum class Interpolation { trilinear, square_filter };
const Choices<Interpolation> kInterpolation{"coupling/cfd_dem", "interpolation.method",
                                            {{"trilinear", Interpolation::trilinear},
                                             {"square_filter", Interpolation::square_filter}}};

class CfdDemCoupling final : public Component {
 public:
  CfdDemCoupling(const std::string& name, const ConfigView& cfg)
      : name_(name), dt_(cfg.number("dt")), particles_(input<ParticleSet>(cfg.string("particles"), Read::lagged)),
        gas_(input<GasView>(cfg.string("gas"), Read::lagged)), forces_(output<ParticleForces>(cfg.string("forces"))),
        eps_out_(output<GridField>(cfg.string("void_fraction"))),
        exchange_(output<gas::InterphaseExchange>(cfg.string("exchange"))) {
    drag_.law = cfg.choice("drag_law", kDragLaws);
    drag_.pressure_gradient_force = cfg.boolean("pressure_gradient_force");
    drag_.near_walls = cfg.choice("near_walls", kNearWalls);
    const auto v = cfg.child("void_fraction_method");
    eps_.method = v.choice("method", kVoidFractionMethods);
    eps_.filter_width = v.number("filter_width");
    eps_.smoothing_passes = int(v.integer("smoothing_passes"));
    eps_.minimum = v.number("minimum");
    const auto in = cfg.child("interpolation");
    if (in.choice("method", kInterpolation) == Interpolation::square_filter)
      drag_.interpolation_filter_width = in.number("filter_width");
    filter_key_ = in.location("filter_width").str() + ": " + in.key_path("filter_width");
  }
  double period() const override { return dt_; }
  // Over ranks it deposits and drags its own share of the particles (ParticleSet::share), and
  // reads the gas only in the cells about them, which it asks the gas to keep current (read_box).
  bool takes_rank_share(const std::string& data) const override {
    return data == particles_.name() || data == gas_.name();
  }
  void setup(SetupContext& ctx) override {
    exchange_ticks_ = ctx.read_interval(exchange_);
    // Over ranks the forces go to every rank only if some reader needs them all (a particle
    // probe); the DEM applies those of the particles its rank owns, which are this rank's share.
    gather_forces_ = !ctx.only_rank_shares_read(forces_);
    // Whether every reader of the void fraction reads only its rank's window of it (a split gas,
    // a porous distributor feeding one): asked at the first deposit after the set-up, once every
    // reader has been set up.
    rank_shares_read_ = ctx.every_reader_takes_rank_share;
    if (gas_->layout) {
      const auto& h = gas_->layout->grid().cells().spacing;
      const double cell = std::min({h[0], h[1], h[2]});
      if (drag_.interpolation_filter_width >= cell)
        throw ConfigError(filter_key_ + ": the square filter (" + std::to_string(drag_.interpolation_filter_width) +
                          " m) must be narrower than the gas cells (" + std::to_string(cell) + " m)");
    }
    // The void fraction of the initial packing, for the gas to start from (gas/vans start()):
    // the particles and the gas's grid are set up before this component (lagged reads).
    if (gas_->layout) deposit();
  }
  void advance(const StepInfo& step) override {
    if (!coupling_) initialise();
    // The void fraction the gas step starting here will use: the particles at its start.
    if (exchange_ticks_ > 0 && step.tick_begin % exchange_ticks_ == 0) deposit();
    forces_->force.resize(particles_->n_owned);
    if (split()) {
      // Over ranks: this rank's share, written in place or sent to every rank (where a reader
      // needs the whole set); the reaction is summed over ranks at the interval's end.
      take_share();
      if (gas_->read_boxes) read_box();
      const std::vector<std::uint32_t>& share = particles_->share;
      share_force_.assign(share.size(), Eigen::Vector3d::Zero());
      accumulator_->add_substep(*coupling_, *gas_->fields, gas_->properties, gas_->wall_velocity_at(step.t_begin),
                                drag_, share_view(), share_force_, step.dt);
      if (gather_forces_) {
        gather_forces();
      } else {
        for (std::size_t q = 0; q < share.size(); ++q) forces_->force[share[q]] = share_force_[q];
      }
    } else {
      accumulator_->add_substep(*coupling_, *gas_->fields, gas_->properties, gas_->wall_velocity_at(step.t_begin), drag_,
                                gas::owned_particles(*particles_), forces_->force, step.dt);
    }
    ++forces_->version;
    // The last sub-step of a gas interval: the reaction that gas step gets, averaged over it.
    if (exchange_ticks_ > 0 && step.tick % exchange_ticks_ == 0) {
      if (split()) {
        // Onto the ranks that own the nodes where the gas is split (rank_sums.hpp), onto every
        // rank where each holds the whole gas.
        gas::InterphaseExchange sum = accumulator_->accumulated();
        if (gas_->boxes) {
          std::vector<GridField*> fields;
          for (int c = 0; c < 3; ++c) fields.push_back(&sum.coefficient[c]), fields.push_back(&sum.source[c]);
          gas::sum_onto_boxes(fields, *gas_->boxes, parallel::comm());
        } else {
          sum = summed_over_ranks(std::move(sum));
        }
        accumulator_->restore(sum, accumulator_->time());
      }
      accumulator_->average_into(*exchange_);
      accumulator_->reset();
    }
  }

 // At a checkpoint (between macro steps) the forces and the void fraction are rewritten before
  // anything reads them; what carries over is the reaction accumulated over the sub-steps of the
  // current gas interval when dt is the DEM step.
  // Over ranks, where the gas keeps its fields current only where they are read: how often the
  // ranks asked it for new read boxes (a particle left its rank's box).
  std::string performance_note(double) const override {
    if (read_box_changes_ == 0) return {};
    return "the ranks' read boxes of the gas set " + std::to_string(read_box_changes_) +
           (read_box_changes_ == 1 ? " time" : " times");
  }
  void save_state(StateArchive& a) const override {
    a.put_int("coupling.initialised", accumulator_ ? 1 : 0);
    if (!accumulator_) return;
    a.put_real("coupling.accumulated_time", accumulator_->time());
    // Over ranks each holds its share's sum: the checkpoint gets the total (a collective).
    const gas::InterphaseExchange sum = split() ? summed_over_ranks(accumulator_->accumulated()) : accumulator_->accumulated();
    for (int c = 0; c < 3; ++c) {
      a.put("coupling.coefficient_" + std::string(1, "xyz"[c]), sum.coefficient[c].values);
      a.put("coupling.source_" + std::string(1, "xyz"[c]), sum.source[c].values);
    }
  }
  void load_state(const StateArchive& a) override {
    if (a.integer("coupling.initialised") == 0) return;
    if (!coupling_) initialise();
    gas::InterphaseExchange sum = accumulator_->accumulated();
    for (int c = 0; c < 3; ++c) {
      for (auto [field, key] : {std::pair{&sum.coefficient[c], "coupling.coefficient_"}, std::pair{&sum.source[c], "coupling.source_"}}) {
        const std::vector<double>& v = a.reals(key + std::string(1, "xyz"[c]));
        if (v.size() != field->values.size()) throw RunError("coupling '" + name_ + "': checkpoint written on another grid");
        field->values = v;
        // Over ranks the total goes to one rank, so that the next sum over ranks counts it once.
        if (split() && parallel::rank() != 0) std::fill(field->values.begin(), field->values.end(), 0.0);
      }
    }
    accumulator_->restore(sum, a.real("coupling.accumulated_time"));
  }

 private:
  void initialise() {
    if (!gas_->layout) throw RunError("coupling '" + name_ + "': gas '" + gas_.name() + "' has not published its grid");
    coupling_ = std::make_unique<gas::DragCoupling>(*gas_->layout);
    accumulator_ = std::make_unique<gas::DragAccumulator>(gas_->layout->grid());
    exchange_->allocate(gas_->layout->grid());
  }
  void deposit() {
    const auto& grid = gas_->layout->grid();
    if (solid_.values.empty()) solid_.allocate(grid.cells(), 1, 0.0);
    eps_out_->allocate(grid.cells(), 1, 1.0);
    eps_out_->units = "1";
    std::fill(solid_.values.begin(), solid_.values.end(), 0.0);
    if (split()) {
      take_share();
      // The solid volume summed onto the ranks whose gas windows read it, where the gas is split
      // and nothing else reads the void fraction whole (a reverse halo exchange, rank_sums.hpp);
      // onto every rank otherwise. The set-up's deposit and the first step's are whole: the gas
      // starts from them (hydrostatic pressure and plug flow through the whole bed).
      const bool to_windows = deposits_++ >= 2 && windows_read();
      gas::compute_void_fraction(*gas_->layout, eps_, share_pos_, share_rad_, solid_, *eps_out_,
                                 [&](GridField& solid) {
                                   if (to_windows) gas::sum_onto_boxes({&solid}, solid_targets(), parallel::comm());
                                   else sum_over_ranks(solid.values);
                                 });
      return;
    }
    gas::compute_void_fraction(*gas_->layout, eps_, std::span(particles_->position.data(), particles_->n_owned),
                               std::span(particles_->radius.data(), particles_->n_owned), solid_, *eps_out_);
  }

  // The cells about this rank's share of the particles, which its drag reads from the gas: the
  // cells holding them and kStencil more on every side (the interpolation's nodes, the pressure
  // gradient's cells beside them), asked of the gas kSlack cells wider still, so that it is asked
  // again only when a particle has moved that far or a new one has come to this rank (a rebuild
  // of the DEM's subdomains). Every rank decides together (one reduction a coupling step), and
  // all ranks' boxes go to the gas when any has changed.
  static constexpr int kStencil = 2, kSlack = 2;
  void read_box() {
    const gas::StaggeredGrid& g = gas_->layout->grid();
    const int nx = g.n(0), nz = g.n(2);
    const Eigen::Vector3d o = g.cells().origin;
    int lo[2] = {nx, nz}, hi[2] = {-1, -1};
    for (const Eigen::Vector3d& x : share_pos_) {
      const int i = std::clamp(int(std::floor((x.x() - o.x()) / g.h(0))), 0, nx - 1);
      const int k = std::clamp(int(std::floor((x.z() - o.z()) / g.h(2))), 0, nz - 1);
      lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i), lo[1] = std::min(lo[1], k), hi[1] = std::max(hi[1], k);
    }
    std::array<int, 4> need{0, 0, 0, 0};  // [x0, x1) x [z0, z1) of cells; empty without particles
    auto widen = [&](int by) {
      return std::array<int, 4>{std::max(lo[0] - by, 0), std::min(hi[0] + 1 + by, nx), std::max(lo[1] - by, 0),
                                std::min(hi[1] + 1 + by, nz)};
    };
    // Across a periodic x the stencil reads the far end's cells (the ghosts' images): all of x.
    if (gas_->layout->kind(0) == gas::AxisKind::periodic && hi[0] >= 0) lo[0] = 0, hi[0] = nx - 1;
    if (hi[0] >= 0) need = widen(kStencil);
    const bool inside = need[0] >= need[1] ||
                        (have_read_box_ && need[0] >= read_box_[0] && need[1] <= read_box_[1] && need[2] >= read_box_[2] &&
                         need[3] <= read_box_[3]);
    if (parallel::max_over_ranks(inside ? 0 : 1) == 0) return;
    if (!inside) read_box_ = hi[0] >= 0 ? widen(kStencil + kSlack) : std::array<int, 4>{0, 0, 0, 0};
    have_read_box_ = true;
    std::vector<std::array<int, 4>> all(static_cast<std::size_t>(parallel::size()));
    MPI_Allgather(read_box_.data(), 4, MPI_INT, all.data(), 4, MPI_INT, parallel::comm());
    gas_->read_boxes(this, all);
    ++read_box_changes_;
  }

  // Whether the void fraction need be whole only on each rank's gas window (decided once).
  bool windows_read() {
    if (windows_read_ < 0) {
      windows_read_ = gas_->windows != nullptr && rank_shares_read_ && rank_shares_read_(eps_out_.name()) ? 1 : 0;
      if (windows_read_ && parallel::is_root())
        spdlog::info("{}: the solid volume goes to the ranks whose gas windows it reaches (a reverse halo exchange), "
                     "not to every rank", name_);
    }
    return windows_read_ == 1;
  }
  // Every rank's window, wider by the smoothing's passes (each pass reads one cell further), and
  // to the field's halo where it reaches the grid's end.
  const gas::RankBoxes& solid_targets() {
    if (targets_.box.empty()) {
      const int wider = std::max(eps_.smoothing_passes, 0);
      targets_ = *gas_->windows;
      for (auto& b : targets_.box)
        for (int d = 0; d < 3; ++d)
          if (b[std::size_t(d)][1] > b[std::size_t(d)][0]) b[std::size_t(d)][0] -= wider, b[std::size_t(d)][1] += wider;
    }
    return targets_;
  }

  // Over ranks (issue 13): each rank computes the void fraction and the drag of its share of the
  // particles (ParticleSet::share, the DEM's split), and the grid sums are added over ranks. The
  // gas then differs from a one-rank run's in the rounding of those sums only.
  bool split() const { return parallel::size() > 1 && particles_->split_over_ranks; }
  static void sum_over_ranks(std::vector<double>& v) {
    MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, MPI_SUM, parallel::comm());
  }
  static gas::InterphaseExchange summed_over_ranks(gas::InterphaseExchange e) {
    for (int c = 0; c < 3; ++c) sum_over_ranks(e.coefficient[c].values), sum_over_ranks(e.source[c].values);
    return e;
  }
  void take_share() {
    const ParticleSet& p = *particles_;
    const std::vector<std::uint32_t>& share = p.share;
    share_pos_.resize(share.size()), share_vel_.resize(share.size()), share_rad_.resize(share.size());
    for (std::size_t q = 0; q < share.size(); ++q) {
      const std::uint32_t i = share[q];
      share_pos_[q] = p.position[i], share_vel_[q] = p.velocity[i], share_rad_[q] = p.radius[i];
    }
  }
  gas::ParticleView share_view() const { return {share_pos_, share_vel_, share_rad_}; }
  // Every rank's share of the forces to every rank: (ParticleSet index, force) records.
  void gather_forces() {
    const int n_ranks = parallel::size();
    const std::vector<std::uint32_t>& share = particles_->share;
    std::vector<double> mine(4 * share.size());
    for (std::size_t q = 0; q < share.size(); ++q)
      mine[4 * q] = double(share[q]), mine[4 * q + 1] = share_force_[q].x(), mine[4 * q + 2] = share_force_[q].y(),
                 mine[4 * q + 3] = share_force_[q].z();
    std::vector<int> counts(static_cast<std::size_t>(n_ranks)), offsets(static_cast<std::size_t>(n_ranks), 0);
    const int n_mine = int(mine.size());
    MPI_Allgather(&n_mine, 1, MPI_INT, counts.data(), 1, MPI_INT, parallel::comm());
    int total = 0;
    for (int r = 0; r < n_ranks; ++r) offsets[std::size_t(r)] = total, total += counts[std::size_t(r)];
    std::vector<double> all(static_cast<std::size_t>(total));
    MPI_Allgatherv(mine.data(), n_mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                   parallel::comm());
    for (std::size_t q = 0; q + 3 < all.size(); q += 4) forces_->force[std::size_t(all[q])] = {all[q + 1], all[q + 2], all[q + 3]};
  }

  std::string name_;
  double dt_;
  Input<ParticleSet> particles_;
  Input<GasView> gas_;
  Output<ParticleForces> forces_;
  Output<GridField> eps_out_;
  Output<gas::InterphaseExchange> exchange_;
  gas::DragSettings drag_;
  std::string filter_key_;
  gas::VoidFractionSettings eps_;
  GridField solid_;
  std::unique_ptr<gas::DragCoupling> coupling_;
  std::unique_ptr<gas::DragAccumulator> accumulator_;
  std::int64_t exchange_ticks_ = 0;
  bool gather_forces_ = true;  // over ranks: some reader needs every particle's force
  std::function<bool(const std::string&)> rank_shares_read_;
  int windows_read_ = -1;  // -1: not yet asked
  int deposits_ = 0;
  gas::RankBoxes targets_;
  std::array<int, 4> read_box_{0, 0, 0, 0};
  bool have_read_box_ = false;
  std::int64_t read_box_changes_ = 0;
  std::vector<Eigen::Vector3d> share_pos_, share_vel_, share_force_;
  std::vector<double> share_rad_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(CfdDemCoupling, "coupling/cfd_dem", "gas-particle drag, pressure force and void fraction, sub-cycled");
}  // namespace vb
