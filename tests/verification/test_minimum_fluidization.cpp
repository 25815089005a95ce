// Verification 6 of issue 4: minimum fluidization of the paper's particles, the paper's own number
// (Guo et al. 2024, section 2.2 and Table 1; docs/CASE.md "Materials": Umf = 0.22 m/s in experiment
// and simulation), through the real coupled CFD-DEM: the gas solver (gas/vans's GasSolver), the
// DEM engine (particles/dem's DemSolver) and the coupling kernels (coupling/cfd_dem's
// DragCoupling, DragAccumulator and compute_void_fraction), stepped as the pipeline steps them:
// per gas step of 1e-4 s the fluid force from the last gas field and the particles after the
// previous DEM step (explicit coupling, held over the DEM sub-steps, as the reference case), the
// DEM sub-steps, then the void fraction deposited from the particles at the step's end (divided
// particle volume, 0.5 mm filter, floor 0.37) and the gas step with the time-averaged implicit
// reaction.
//
// Shortcuts, each chosen so the seconds-long test still measures the paper's numbers (which
// of them could bias what):
//  - A 4 x 4 mm cross-section (2 x 2 cells of the paper's 2 mm), walls on all four sides, a
//    12 mm bed (six cells, 1768 particles) on a DEM-only plate at z = 4 mm, over a 2 mm layer
//    of fixed distributor particles and a 2 mm plenum, as the paper's bed sits on its virtual
//    distributor (see the comment in the test). Umf depends on the voidage (Ergun: about +8 %
//    per +0.01 of eps), so the voidage is measured from the deposited particles and printed.
//  - The pour is frictionless (restitution 0.3, only to settle it sooner) and the side walls
//    are frictionless throughout: the paper's particles are "randomly and closely packed"
//    (section 2.2), which a frictionless pour gives (a frictional one in a column 8 diameters
//    wide stays looser: mu = 0.05 gave eps 0.403, 0.1 gave 0.406 here); and side-wall friction
//    in so narrow a column (Janssen) would carry part of the bed on the walls, which a bed
//    20 x 400 diameters does not. Measured voidage 0.397 in the bed's cells (walls included),
//    0.394 from the particle volume; the paper's bed (60 mm fill of 1,066,671 particles on
//    200 x 10 mm) averages 0.41 including its looser top and wall layers. The fluidization uses
//    the paper's contact values (e = 0.9, mu = 0.35) between particles.
//  - The bed's top is cut at a cell face (particles with centres above it removed after the
//    pour). A bed surface inside a cell dilutes that cell's void fraction, so its particles feel
//    the drag of a looser bed and lift only at a higher U. Even at a cell face the top particles
//    interpolate towards the empty cell above: with six cells this lowers the fixed-bed rise by
//    ~5 % and raises the measured Umf over Ergun's at the bed's voidage (0.2245 against 0.210);
//    in the paper's 30-cell bed the effect is 1/5 of that. It biases Umf upwards only.
//  - Free-slip side walls for the gas (see column_config): no effect on a packed or fluidized
//    bed's pressure drop other than removing an interpolation artefact.
//  - DEM step 1e-5 s (0.19 of the Rayleigh time at E = 1e6 Pa; the paper's 1e-6 s only resolves
//    contacts more finely), the pour's 2e-5 s. Neither the plateau (a force balance) nor the
//    fixed-bed rise (drag on particles at rest) depends on the contact resolution.
//  - Short holds per velocity (8 ms for a fixed bed, 60 ms once it lifts; see the test): the gas
//    in a packed bed relaxes in ~1e-4 s (pressure diffusion k p / (mu eps) over 12 mm).
//
// The distributor part uses fixed particles, so it needs no DEM: a 30 mm layer (d = 0.49 mm) at
// the case files' number density (532,682 particles in 200 x 10 x 30 mm), at the operating
// point U = 0.30 m/s (docs/CASE.md), compared with the paper's bed pressure drop, which the first
// part shows to be the bed's weight per area.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/gas/kernels/ergun.hpp"
#include "components/particles/packing/generate.hpp"
#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/scene.hpp"
#include "tests/verification/umf_fit.hpp"

using namespace vb;

namespace {

constexpr double kRhoP = 2500.0;  // kg/m^3, docs/CASE.md
constexpr double kG = 9.81;
constexpr double kCell = 2e-3;    // the paper's cell
constexpr double kLx = 4e-3, kLy = 4e-3, kLz = 50e-3;
constexpr double kPlate = 4e-3;   // DEM-only plate, on a 2 mm distributor layer above a 2 mm plenum
constexpr double kBedTop = kPlate + 12e-3;  // cut height, a cell face
constexpr double kPourTop = 45e-3;          // the pour starts from a loose lattice up to here

gas::GasConfig column_config(double lz, std::function<double(double)> inlet) {
  gas::GasConfig c;
  // Free-slip side walls for the gas. Gas wall shear is negligible in a packed or fluidized bed
  // (Darcy flow is plug flow up to a Brinkman layer of sqrt(permeability) ~ 0.5 um), but a
  // no-slip wall makes the gas velocity interpolated to a particle fall linearly to zero over
  // the half cell next to the wall: in a 2-cell column that would remove about half of the drag.
  c.boundaries.x_walls = gas::SideWall::free_slip;
  c.boundaries.y_walls = gas::SideWall::free_slip;
  c.grid.cells = {int(std::lround(kLx / kCell)), int(std::lround(kLy / kCell)), int(std::lround(lz / kCell))};
  c.grid.spacing = Eigen::Vector3d(kCell, kCell, kCell);
  c.boundaries.inlet_superficial_velocity = std::move(inlet);
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -kG); };
  return c;
}

double layer_mean_pressure(const gas::GasSolver& s, int k) {
  double p = 0.0;
  for (int j = 0; j < s.grid().n(1); ++j)
    for (int i = 0; i < s.grid().n(0); ++i) p += s.fields().pressure(i, j, k);
  return p / double(s.grid().n(0) * s.grid().n(1));
}

// Material 0: the particles and the plate; material 1: the side walls (same moduli).
dem::MaterialTable glass(double restitution, double friction, double side_wall_friction) {
  dem::Material m;  // docs/CASE.md: E = 1e6 Pa, nu = 0.22, rho = 2500
  m.restitution_normal = m.restitution_tangential = restitution;
  m.friction = friction;
  dem::MaterialTable t;
  t.add(m);
  t.add(m);
  t.set_pair(0, 1, dem::PairProperties{restitution, restitution, side_wall_friction, 0.0});
  return t;
}

dem::DemSettings column_settings(double dt, double lz) {
  dem::DemSettings s;
  s.dt = dt;
  s.domain_lo = {0, 0, 0};
  s.domain_hi = {kLx, kLy, lz};
  s.threads = 1;
  s.allow_large_dt = dt > 1e-5;
  return s;
}

void add_column_walls(dem::DemSolver& dem, double lz) {
  dem.add_wall(dem::Wall({0, 0, kPlate}, {0, 0, 1}, 0, "plate"));
  dem.add_wall(dem::Wall({0, 0, lz}, {0, 0, -1}, 0, "lid"));
  dem::add_side_walls(dem, {0, 0, 0}, {kLx, kLy, lz}, nullptr, 1);
}

// Pours the paper's size distribution onto the plate, settles it and cuts it at kBedTop.
ParticleSet poured_bed() {
  GenerateRequest req;
  req.lo = {0, 0, kPlate};
  req.hi = {kLx, kLy, kPourTop - 1e-3};
  req.size = {0.5e-3, 0.03e-3, 0.4e-3, 0.6e-3};  // docs/CASE.md phase 1
  req.count = 1950;
  req.seed = 21;
  const Packing pk = generate_loose_packing(req);
  ParticleSet ps;
  for (std::size_t i = 0; i < pk.size(); ++i) dem::add_sphere(ps, pk.position[i], 0.5 * pk.diameter[i], kRhoP);
  // The pour's step is 2e-5 s (0.38 of the Rayleigh time): the pour only has to end at rest in
  // a random packing, whose voidage is measured.
  dem::DemSolver dem(column_settings(2e-5, kPourTop), glass(0.3, 0.0, 0.0));
  add_column_walls(dem, kPourTop);
  dem.set_gravity(dem::constant_gravity({0, 0, -kG}));
  dem.initialise(ps, 0.0);
  dem.run(6000);
  dem.copy_to(ps);
  ParticleSet bed;
  for (std::size_t i = 0; i < ps.n_owned; ++i)
    if (ps.position[i].z() < kBedTop) dem::add_sphere(bed, ps.position[i], ps.radius[i], kRhoP);
  return bed;
}

struct Step {
  double U, dp, dp_sd;
};

}  // namespace

TEST(GasVerification, MinimumFluidizationOfThePapersBed) {
  // One core: the DEM's neighbour search takes omp_get_max_threads() whatever its settings say.
  const int omp_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{omp_threads};
  const ParticleSet bed0 = poured_bed();
  // Weight per area net of buoyancy, from the particles present: sum m g (1 - rho_g/rho_p) / A.
  double mass = 0.0, solid = 0.0;
  for (std::size_t i = 0; i < bed0.n_owned; ++i) {
    mass += bed0.mass[i];
    solid += bed0.mass[i] / kRhoP;
  }

  // Superficial velocities, each ramped over 2 ms from the previous one and held: 8 ms up to
  // 0.20 m/s (a fixed bed only needs the gas to settle), 60 ms from 0.25 m/s (a bed lifted by
  // an excess Delta p - W of 10 % of its weight accelerates at 0.1 g and needs ~25 ms to dilate
  // by the ~5 % that relieves the excess). Averages over the last 4 ms, resp. the last 45 ms
  // (the fluidized column slugs: Delta p fluctuates by 3-8 %; 40 ms holds averaged over 25 ms
  // left the 0.35 m/s point 10 % above the weight).
  const std::vector<double> levels = {0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35};
  const double ramp = 0.002;
  std::vector<long> level_end;  // gas steps
  std::vector<long> level_average_from;
  for (double u : levels) {
    const long hold = u < 0.249 ? 80 : 600;
    const long start = level_end.empty() ? 0 : level_end.back();
    level_end.push_back(start + hold);
    level_average_from.push_back(start + (u < 0.249 ? 40 : 150));
  }
  auto level_of = [&](long step) {
    std::size_t n = 0;
    while (n + 1 < levels.size() && step >= level_end[n]) ++n;
    return n;
  };
  auto inlet = [&](double t) {
    const long step = long(std::floor(t / 1e-4 + 1e-9));
    const std::size_t n = level_of(std::max(step - 1, 0L));
    const double start = n > 0 ? double(level_end[n - 1]) * 1e-4 : 0.0;
    const double prev = n > 0 ? levels[n - 1] : 0.0;
    const double s = std::min((t - start) / ramp, 1.0);
    return prev + s * (levels[n] - prev);
  };
  // A fixed layer of distributor particles fills the cell below the plate (z = 2-4 mm), as the
  // paper's bed sits on its virtual distributor: without it the bed's bottom particles would
  // interpolate the void fraction and gas velocity of an empty plenum cell and feel much less
  // drag (measured: the fixed-bed rise ~20 % low, Umf ~30 % high in a 12 mm bed). Its own
  // pressure drop is measured in the empty column (no bed) at the same velocities and
  // subtracted, as the distributor's is in an experiment. 71 particles of 0.49 mm per cell at
  // random positions (eps 0.453, the case files' number density), kept 0.25 mm inside the layer
  // so the 0.5 mm filter deposits them in it.
  std::vector<Eigen::Vector3d> dist_x;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      for (int p = 0; p < 71; ++p)
        dist_x.emplace_back((i + u01(rng)) * kCell, (j + u01(rng)) * kCell,
                            kPlate - kCell + 0.25e-3 + 1.5e-3 * u01(rng));
  const std::size_t n_bed = bed0.n_owned, n_all = n_bed + dist_x.size();
  std::vector<Eigen::Vector3d> all_x(n_all), all_v(n_all, Eigen::Vector3d::Zero()), all_f(n_all);
  std::vector<double> all_r(n_all, 0.49e-3 / 2);
  std::copy(dist_x.begin(), dist_x.end(), all_x.begin() + std::ptrdiff_t(n_bed));

  const double dt_gas = 1e-4;
  const int substeps = 10;
  long gas_iterations = 0;
  double eps_bed = 0.0, rho_g = 0.0;
  // The pressure drop across the column (plenum cell minus top cell, less the gas's own
  // hydrostatic head), averaged over the end of each level; with the bed or without it.
  auto run = [&](bool with_bed) {
    gas::GasSolver gas(column_config(kLz, inlet));
    gas::VoidFractionSettings vf;  // the reference case's: DPVM, 0.5 mm filter, floor 0.37
    vf.threads = 1;                // one core, as the DEM
    gas::DragSettings drag;        // Gidaspow, the paper's
    drag.threads = 1;
    GridField solid_work;
    ParticleSet ps = bed0;
    auto sync = [&] {
      if (with_bed)
        for (std::size_t i = 0; i < n_bed; ++i) all_x[i] = ps.position[i], all_v[i] = ps.velocity[i], all_r[i] = ps.radius[i];
      const std::size_t b = with_bed ? 0 : n_bed;
      gas::compute_void_fraction(gas.layout(), vf, std::span(all_x).subspan(b), std::span(all_r).subspan(b),
                                 solid_work, gas.void_fraction());
    };
    sync();
    gas.initialise(0.0);
    if (with_bed) {
      // Voidage of the packed bed: its cells between the plate and the cut (walls included).
      const int k_lo = int(std::lround(kPlate / kCell)), k_hi = int(std::lround(kBedTop / kCell));
      for (int k = k_lo; k < k_hi; ++k)
        for (int j = 0; j < gas.grid().n(1); ++j)
          for (int i = 0; i < gas.grid().n(0); ++i) eps_bed += gas.void_fraction()(i, j, k);
      eps_bed /= double((k_hi - k_lo) * gas.grid().n(0) * gas.grid().n(1));
      rho_g = gas.fields().density(0, 0, 1);
    }
    dem::DemSolver dem(column_settings(1e-5, kLz), glass(0.9, 0.35, 0.0));  // the paper's contact values
    add_column_walls(dem, kLz);
    dem.set_gravity(dem::constant_gravity({0, 0, -kG}));
    if (with_bed) dem.initialise(ps, 0.0);
    gas::DragCoupling coupling(gas.layout());
    gas::DragAccumulator acc(gas.grid());
    std::vector<Eigen::Vector3d> fluid_force(n_bed, Eigen::Vector3d::Zero());
    const int k_top = gas.grid().n(2) - 1;
    const double dz = k_top * kCell;
    std::vector<Step> curve;
    double sum = 0.0, sum2 = 0.0;
    int samples = 0;
    for (long n = 0; n < level_end.back(); ++n) {
      const double t = double(n) * dt_gas;
      const std::size_t b = with_bed ? 0 : n_bed;
      acc.reset();
      acc.add_substep(coupling, gas.fields(), gas.config().gas, 0.0, drag,
                      gas::ParticleView{std::span(all_x).subspan(b), std::span(all_v).subspan(b),
                                        std::span(all_r).subspan(b)},
                      std::span(all_f).subspan(b), dt_gas);
      if (with_bed) {
        std::copy(all_f.begin(), all_f.begin() + std::ptrdiff_t(n_bed), fluid_force.begin());
        dem.set_external_forces(fluid_force);
        dem.run(substeps);
        dem.copy_to(ps);
      }
      sync();
      acc.average_into(gas.exchange());
      gas_iterations += gas.step(t, dt_gas).iterations;
      const double dp = layer_mean_pressure(gas, 0) - layer_mean_pressure(gas, k_top) -
                        gas.fields().density(0, 0, 1) * kG * dz;
      const std::size_t lv = level_of(n);
      if (n >= level_average_from[lv]) sum += dp, sum2 += dp * dp, ++samples;
      if (n + 1 == level_end[lv]) {
        const double m = sum / samples;
        curve.push_back({levels[curve.size()], m, std::sqrt(std::max(sum2 / samples - m * m, 0.0))});
        sum = sum2 = 0.0, samples = 0;
      }
    }
    return curve;
  };
  const std::vector<Step> blank = run(false);
  std::vector<Step> curve = run(true);
  for (std::size_t q = 0; q < curve.size(); ++q) curve[q].dp -= blank[q].dp;
  const double eps_bulk = 1.0 - solid / (kLx * kLy * (kBedTop - kPlate));
  const double weight = mass * kG * (1.0 - rho_g / kRhoP) / (kLx * kLy);

  std::printf("[ figures  ] free bed: %zu particles (d 0.4-0.6 mm), %.0f x %.0f mm, voidage %.4f (cells) %.4f "
              "(bulk, 12 mm), weight per area net of buoyancy %.2f Pa\n",
              bed0.n_owned, kLx * 1e3, kLy * 1e3, eps_bed, eps_bulk, weight);
  std::printf("[ figures  ] gas: %ld outer iterations in %ld steps\n", gas_iterations, 2 * level_end.back());
  for (const Step& s : curve)
    std::printf("[ figures  ] U = %.3f m/s: bed pressure drop %.2f Pa (sd %.2f), %.3f of the weight\n", s.U, s.dp,
                s.dp_sd, s.dp / weight);
  for (const Step& s : blank) std::printf("[ figures  ] U = %.3f m/s: distributor cell alone %.2f Pa\n", s.U, s.dp);

  // Plateau: the points at 1.4 Umf and beyond (U >= 0.30, the paper's operating point), each
  // within 5 % of the weight; Umf by the usual construction (umf_fit.hpp: Kunii & Levenspiel,
  // the fixed-bed branch fitted with Ergun's form and intersected with the plateau).
  std::vector<double> us, dps;
  for (const Step& s : curve) {
    us.push_back(s.U), dps.push_back(s.dp);
    if (s.U >= 0.30 - 1e-12) {
      EXPECT_NEAR(s.dp / weight, 1.0, 0.05) << "U = " << s.U;
    }
  }
  const vb::testing::UmfFit fit = vb::testing::fit_umf(us, dps, weight);
  ASSERT_GT(fit.plateau_points, 0);
  ASSERT_GE(fit.fixed_points, 2);
  const double plateau = fit.plateau, a = fit.a, b = fit.b, umf = fit.umf;
  const int fixed = fit.fixed_points;
  // For comparison: Ergun's Umf at the measured voidage and the Sauter mean of the particles.
  double d2 = 0, d3 = 0;
  for (std::size_t i = 0; i < bed0.n_owned; ++i) {
    d2 += std::pow(2 * bed0.radius[i], 2);
    d3 += std::pow(2 * bed0.radius[i], 3);
  }
  const double d32 = d3 / d2;
  double lo = 0.01, hi = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double u = 0.5 * (lo + hi);
    (gas::ergun_pressure_gradient(u, eps_bed, rho_g, d32, 1.8e-5) * (kBedTop - kPlate) > weight ? hi : lo) = u;
  }
  std::printf("[ figures  ] fixed-bed fit on %d points: dp = %.1f U + %.1f U^2; plateau %.2f Pa (%.3f of the "
              "weight); Umf = %.4f m/s (paper 0.22; Ergun at the bed's voidage and d32 = %.3f mm: %.4f)\n",
              fixed, a, b, plateau, plateau / weight, umf, d32 * 1e3, 0.5 * (lo + hi));
  EXPECT_NEAR(umf / 0.22, 1.0, 0.10);
  // A realistic packing (the paper's bed: eps 0.41; poured beds 0.36-0.42).
  EXPECT_GT(eps_bed, 0.37);
  EXPECT_LT(eps_bed, 0.44);
}

// The virtual distributor's pressure drop relative to the bed's (docs/CASE.md "Geometry": roughly half
// of the bed's; the paper, section 2.2). The layer: 30 mm of fixed particles
// of d = 0.49 mm at the case files' number density, 532,682 in 200 x 10 x 30 mm (solids 0.5469),
// here exactly 71 per 2 mm cell (solids 0.5467) at random positions in a 2 x 2-cell column with
// periodic sides (the paper's layer is 100 cells wide); the gas sees it through the centroid void
// fraction (uniform in the layer, so the method does not matter) and Gidaspow drag, at the
// operating point U = 0.30 m/s. The bed's pressure drop at U = 0.30 m/s > Umf is its weight per
// area (the test above): 1,066,671 particles of the paper's size distribution (normal 0.5 +-
// 0.03 mm truncated to 0.4-0.6 mm, 2500 kg/m^3) on 200 x 10 mm. Band: 40-60 % ("about 50 %").
TEST(GasVerification, DistributorPressureDropRelativeToBed) {
  const double U = 0.30, d = 0.49e-3, layer_lo = 4e-3, layer_hi = 34e-3;
  gas::GasConfig c = column_config(40e-3, [U](double) { return U; });
  c.boundaries.x_walls = gas::SideWall::periodic;
  c.boundaries.y_walls = gas::SideWall::periodic;
  gas::GasSolver gas(c);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
  const int per_cell = 71;
  for (int k = int(std::lround(layer_lo / kCell)); k < int(std::lround(layer_hi / kCell)); ++k)
    for (int j = 0; j < gas.grid().n(1); ++j)
      for (int i = 0; i < gas.grid().n(0); ++i)
        for (int p = 0; p < per_cell; ++p) {
          x.emplace_back((i + u01(rng)) * kCell, (j + u01(rng)) * kCell, (k + u01(rng)) * kCell);
          v.emplace_back(Eigen::Vector3d::Zero());
          r.push_back(d / 2);
        }
  gas::VoidFractionSettings vf;
  vf.method = gas::VoidFractionMethod::centroid;
  vf.threads = 1;
  gas::DragSettings drag;
  drag.threads = 1;
  GridField solid;
  gas::compute_void_fraction(gas.layout(), vf, x, r, solid, gas.void_fraction());
  gas.initialise(0.0);
  const double eps = gas.void_fraction()(0, 0, 10);
  gas::DragCoupling coupling(gas.layout());
  std::vector<Eigen::Vector3d> force(x.size());
  const double dt = 1e-4;
  // 60 steps of 1e-4 s: the gas relaxes through the fixed layer in ~1e-4 s (pressure diffusion).
  for (int n = 0; n < 60; ++n) {
    gas.exchange().clear();
    coupling.apply(gas.fields(), c.gas, 0.0, drag, gas::ParticleView{x, v, r}, force, &gas.exchange());
    gas.step(n * dt, dt);
  }
  const int k_top = gas.grid().n(2) - 1;
  const double rho_g = gas.fields().density(0, 0, 0);
  const double dp_layer = layer_mean_pressure(gas, 0) - layer_mean_pressure(gas, k_top) - rho_g * kG * k_top * kCell;
  const double ergun = gas::ergun_pressure_gradient(U, eps, rho_g, d, c.gas.viscosity) * (layer_hi - layer_lo);

  // <d^3> of the truncated normal by Simpson's rule.
  auto pdf = [](double dd) { return std::exp(-0.5 * std::pow((dd - 0.5e-3) / 0.03e-3, 2)); };
  double w = 0.0, w3 = 0.0;
  const int m = 2000;
  for (int q = 0; q <= m; ++q) {
    const double dd = 0.4e-3 + 0.2e-3 * q / m;
    const double s = (q == 0 || q == m) ? 1.0 : (q % 2 ? 4.0 : 2.0);
    w += s * pdf(dd);
    w3 += s * pdf(dd) * dd * dd * dd;
  }
  const double mean_d3 = w3 / w;
  const double bed_weight =
      1066671.0 * (kRhoP - rho_g) * std::numbers::pi / 6.0 * mean_d3 * kG / (0.2 * 0.01);
  const double ratio = dp_layer / bed_weight;
  std::printf("[ figures  ] distributor: %zu fixed particles, eps %.4f, U = %.2f m/s: dp %.1f Pa over 30 mm "
              "(Ergun %.1f Pa); the paper's bed: weight per area %.1f Pa; distributor / bed = %.3f (paper: about 0.5)\n",
              x.size(), eps, U, dp_layer, ergun, bed_weight, ratio);
  EXPECT_GT(ratio, 0.40);
  EXPECT_LT(ratio, 0.60);
}
