// distributor/porous: the virtual distributor as a porous zone the gas sees and that holds no
// particles (components/distributor/README.md). It stands in for distributor/packed where the
// DEM never meets the distributor's particles (a plate above them: Methods 1, 1o, 3, 4, 4o),
// which the coupling would otherwise deposit and drag every gas step.
//
// Its step over [t_b, t_e] (the gas step) reads the void fraction and the drag reaction that the
// coupling computed from the particles for that gas step (same-step reads) and the gas at t_b
// (lagged), places the zone at z + delta(t_b) with velocity delta'(t_b), and writes for the gas
// the void fraction (P1) and the exchange (P2) of kernels/porous_zone.hpp added to the
// particles'. Its set-up writes the void fraction of t = 0 (after the coupling's deposit), which
// the gas starts from (gas/vans start()).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "components/distributor/kernels/porous_zone.hpp"
#include "components/gas/gas_view.hpp"
#include "components/particles/packing/packing_file.hpp"
#include "framework/core/component.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb {
namespace {

const Choices<gas::DragLaw> kPorousDragLaws{"distributor/porous", "drag_law",
                                            {{"gidaspow", gas::DragLaw::gidaspow},
                                             {"wen_yu", gas::DragLaw::wen_yu},
                                             {"di_felice", gas::DragLaw::di_felice},
                                             {"beetstra", gas::DragLaw::beetstra}}};

class PorousDistributor final : public Component {
 public:
  PorousDistributor(const std::string& name, const ConfigView& cfg)
      : name_(name), where_(cfg.location().str() + ": " + cfg.path()), dt_(cfg.number("dt")),
        gas_(input<GasView>(cfg.string("gas"), Read::lagged)),
        eps_in_(input_named_by<GridField>(cfg, "particle_void_fraction")),
        exchange_in_(input_named_by<gas::InterphaseExchange>(cfg, "particle_exchange")),
        motion_(input_named_by<MotionLawPtr>(cfg, "motion")), eps_out_(output<GridField>(cfg.string("void_fraction"))),
        exchange_out_(output<gas::InterphaseExchange>(cfg.string("exchange"))) {
    parallel::replicate_over_ranks(cfg);
    law_ = cfg.choice("drag_law", kPorousDragLaws);
    minimum_ = cfg.number("minimum");
    if (cfg.has("z_range")) {
      const auto z = cfg.numbers("z_range");
      if (!(z[1] > z[0])) cfg.fail("z_range", "z_top must exceed z_bottom");
      z_lo_ = z[0], z_hi_ = z[1];
      has_range_ = true;
    }
    if (cfg.has("voidage")) voidage_ = cfg.number("voidage");
    if (cfg.has("diameter")) diameter_ = cfg.number("diameter");
    const auto key = [&cfg](const std::string& k) { return cfg.location(k).str() + ": " + cfg.key_path(k); };
    voidage_key_ = key(cfg.has("voidage") ? "voidage" : cfg.has("file") ? "file" : "");
    range_key_ = key(cfg.has("z_range") ? "z_range" : cfg.has("file") ? "file" : "");
    if (cfg.has("file")) {
      file_ = cfg.resolve_path("file");
      file_key_ = key("file");
      if (!std::filesystem::exists(file_)) {
        // As distributor/packed: a packing still to be poured is checked with its stand_in.
        if (!(check_mode() && cfg.has("stand_in")))
          cfg.fail("file", "particle file '" + file_ + "' not found" +
                               (cfg.has("stand_in") ? std::string(" (its stand_in is used only by vibrobed check and graph)") : ""));
        parse_stand_in(cfg.child("stand_in"));
        spdlog::warn("{}: particle file '{}' does not exist yet; the zone is checked with its stand_in", file_key_, file_);
        file_.clear();
      }
    } else if (!(has_range_ && voidage_ > 0.0 && diameter_ > 0.0)) {
      cfg.fail("", "give 'file' (the packing the zone stands in for) or all of 'z_range', 'voidage' and 'diameter'");
    }
  }
  double period() const override { return dt_; }

  void setup(SetupContext& ctx) override {
    if (!gas_->layout) throw ConfigError(where_ + ": gas '" + gas_.name() + "' has not published its grid");
    const auto& grid = gas_->layout->grid();
    if (!file_.empty()) zone_from_packing(grid);
    if (!(voidage_ < 1.0)) throw ConfigError(fmt::format("{}: the zone holds no solid (voidage {:g})", voidage_key_, voidage_));
    if (voidage_ < minimum_)
      throw ConfigError(fmt::format("{}: the zone's voidage {:g} is below the void fraction floor 'minimum' ({:g})", voidage_key_,
                                    voidage_, minimum_));
    const double z0 = grid.cells().origin.z(), z1 = z0 + grid.n(2) * grid.h(2);
    if (!(z_hi_ > z0 && z_lo_ < z1))
      throw ConfigError(fmt::format("{}: the zone z = [{:g}, {:g}] m lies outside the gas grid z = [{:g}, {:g}] m", range_key_,
                                    z_lo_, z_hi_, z0, z1));
    if (eps_in_.declared() && eps_in_->grid.cells != grid.cells().cells)
      throw ConfigError(where_ + ": void fraction '" + eps_in_.name() + "' is not on the gas grid (the coupling deposits it at set-up)");
    spdlog::info("{}: porous zone z = {:.6g}-{:.6g} m, voidage {:.4f}, d_p = {:.4g} m", name_, z_lo_, z_hi_, voidage_, diameter_);
    exchange_out_->allocate(grid);
    write_void_fraction(ctx.restarting ? ctx.restart_time : 0.0);
    rank_shares_read_ = ctx.every_reader_takes_rank_share;
  }
  // Its void fraction is the particles' one changed cell by cell, and its exchange at a face reads
  // the two cells beside it: it needs the particles' void fraction only where its own readers
  // need it, so where they all read only their rank's window (a split gas), so does it.
  // Its exchange is computed at every face of the zone from the gas about it, but a split gas
  // reads the exchange only at the nodes its rank owns, whose neighbours lie in its window.
  bool takes_rank_share(const std::string& data) const override {
    if (data == gas_.name()) return true;
    return eps_in_.declared() && data == eps_in_.name() && rank_shares_read_ && rank_shares_read_(eps_out_.name());
  }

  // Nothing carries over between steps: both outputs are rewritten before the gas reads them.
  void advance(const StepInfo& step) override {
    write_void_fraction(step.t_begin);
    write_exchange(step.t_begin);
  }

 private:
  struct Placement {
    double lo, hi, velocity;
  };
  Placement zone_at(double t) const {
    const Kinematics k = motion_.declared() ? (*motion_)->at(t) : Kinematics{};
    return {z_lo_ + k.displacement, z_hi_ + k.displacement, k.velocity};
  }

  void parse_stand_in(const ConfigView& s) {
    const auto lo = s.numbers("lo"), hi = s.numbers("hi");
    const double d = s.child("diameter").number("mean");
    const double volume = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    const double solid = s.has("packing_fraction") ? s.number("packing_fraction")
                         : s.has("count")         ? double(s.integer("count")) * std::numbers::pi / 6.0 * d * d * d / volume
                                                  : 0.5;
    if (!has_range_) z_lo_ = lo[2], z_hi_ = hi[2];
    if (!(voidage_ > 0.0)) voidage_ = std::clamp(1.0 - solid, minimum_, 0.999);
    if (!(diameter_ > 0.0)) diameter_ = d;
  }

  // Extent, voidage and Sauter diameter of the packing, over the gas grid's width and depth.
  void zone_from_packing(const gas::StaggeredGrid& grid) {
    Packing p;
    try {
      p = read_packing(file_);
    } catch (const ConfigError& e) {
      throw ConfigError(file_key_ + ": " + e.what());
    }
    std::vector<double> d;
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double z = p.position[i].z(), r = 0.5 * p.diameter[i];
      if (has_range_ && (z < z_lo_ || z > z_hi_)) continue;
      d.push_back(p.diameter[i]);
      lo = std::min(lo, z - r), hi = std::max(hi, z + r);
    }
    if (d.empty()) throw ConfigError(file_key_ + ": no particle of '" + file_ + "' lies in the zone");
    if (!has_range_) z_lo_ = lo, z_hi_ = hi;
    const double area = grid.n(0) * grid.h(0) * grid.n(1) * grid.h(1);
    const auto zone = distributor::packing_zone(d, area * (z_hi_ - z_lo_));
    if (!(voidage_ > 0.0)) voidage_ = zone.voidage;
    if (!(diameter_ > 0.0)) diameter_ = zone.sauter_diameter;
  }

  void write_void_fraction(double t) {
    const auto& grid = gas_->layout->grid();
    GridField& eps = *eps_out_;
    if (eps.values.empty()) {
      eps.allocate(grid.cells(), 1, 1.0);
      eps.units = "1";
    }
    const bool particles = eps_in_.declared() && !eps_in_->values.empty();
    const Placement z = zone_at(t);
    const double z0 = grid.cells().origin.z(), h = grid.h(2);
    for (int k = 0; k < grid.n(2); ++k) {
      const double c = distributor::covered_fraction(z0 + k * h, z0 + (k + 1) * h, z.lo, z.hi);
      for (int j = 0; j < grid.n(1); ++j)
        for (int i = 0; i < grid.n(0); ++i) {
          const double ep = particles ? (*eps_in_)(i, j, k) : 1.0;
          eps(i, j, k) = c > 0.0 ? distributor::zone_void_fraction(ep, c, voidage_, minimum_) : ep;
        }
    }
  }

  void write_exchange(double t) {
    const gas::BoundaryLayout& layout = *gas_->layout;
    const auto& grid = layout.grid();
    const gas::GasFields& f = *gas_->fields;
    gas::InterphaseExchange& out = *exchange_out_;
    if (exchange_in_.declared() && !exchange_in_->coefficient[0].values.empty()) out = *exchange_in_;
    else out.clear();
    const Placement z = zone_at(t);
    const Eigen::Vector3d v(0.0, 0.0, z.velocity);
    const GridField& eps = *eps_out_;
    const double mu = gas_->properties.viscosity, z0 = grid.cells().origin.z(), h = grid.h(2);
    const int n[3] = {grid.n(0), grid.n(1), grid.n(2)};
    auto periodic = [&](int d) { return layout.kind(d) == gas::AxisKind::periodic; };
    // Cell index along d of a neighbour, wrapped on periodic axes and held at the wall otherwise.
    auto cell = [&](int d, int m) { return periodic(d) ? (m % n[d] + n[d]) % n[d] : std::clamp(m, 0, n[d] - 1); };
    // The gas velocity at a cell centre relative to the zone: the mean of the cell's two faces.
    auto centre_slip = [&](int i, int j, int k) {
      Eigen::Vector3d s;
      for (int b = 0; b < 3; ++b) {
        int hi[3] = {i, j, k};
        hi[b] = periodic(b) ? (hi[b] + 1) % n[b] : hi[b] + 1;
        s[b] = 0.5 * (f.velocity[b](i, j, k) + f.velocity[b](hi[0], hi[1], hi[2])) - v[b];
      }
      return s;
    };
    for (int a = 0; a < 3; ++a) {
      const int top[3] = {layout.core_hi(a, 0), layout.core_hi(a, 1), layout.core_hi(a, 2)};
      for (int k = 0; k <= top[2]; ++k) {
        // The z-range of the face's control volume: its cell's for x and y faces, the half cells
        // on either side for z faces.
        const double c = a == 2 ? distributor::covered_fraction(z0 + (k - 0.5) * h, z0 + (k + 0.5) * h, z.lo, z.hi)
                                : distributor::covered_fraction(z0 + k * h, z0 + (k + 1) * h, z.lo, z.hi);
        if (c <= 0.0) continue;
        for (int j = 0; j <= top[1]; ++j)
          for (int i = 0; i <= top[0]; ++i) {
            // The two cells the face separates (one at a non-periodic boundary face).
            int L[3] = {i, j, k}, R[3] = {i, j, k};
            L[a] = cell(a, L[a] - 1), R[a] = cell(a, R[a]);
            const double eps_f = 0.5 * (eps(L[0], L[1], L[2]) + eps(R[0], R[1], R[2]));
            const double rho_f = 0.5 * (f.density(L[0], L[1], L[2]) + f.density(R[0], R[1], R[2]));
            Eigen::Vector3d slip = 0.5 * (centre_slip(L[0], L[1], L[2]) + centre_slip(R[0], R[1], R[2]));
            slip[a] = f.velocity[a](i, j, k) - v[a];
            const double K = distributor::zone_exchange_coefficient(law_, c, voidage_, diameter_, eps_f, rho_f, mu, slip.norm());
            out.coefficient[a](i, j, k) += K;
            out.source[a](i, j, k) += K * v[a];
          }
      }
    }
  }

  std::string name_, where_;
  double dt_;
  Input<GasView> gas_;
  Input<GridField> eps_in_;
  Input<gas::InterphaseExchange> exchange_in_;
  Input<MotionLawPtr> motion_;
  Output<GridField> eps_out_;
  std::function<bool(const std::string&)> rank_shares_read_;
  Output<gas::InterphaseExchange> exchange_out_;
  gas::DragLaw law_ = gas::DragLaw::gidaspow;
  double minimum_ = 0.37;
  double z_lo_ = 0.0, z_hi_ = 0.0, voidage_ = 0.0, diameter_ = 0.0;
  bool has_range_ = false;
  std::string voidage_key_, range_key_, file_, file_key_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(PorousDistributor, "distributor/porous",
                            "virtual distributor as a porous zone for the gas (Ergun through the drag law), no particles");
}  // namespace vb
