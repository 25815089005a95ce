// distributor/porous through the path of a user's run: tests/verification/pipelines/porous_column.yaml
// (a gas column holding only the porous zone, no particles) run by the real `vibrobed run` binary
// (VIBROBED_BINARY), the pressure drop read back from probes.h5.
//
// The reference is Ergun's equation (Ergun 1952, Chem. Eng. Prog. 48:89), for a bed of height H,
// voidage eps, sphere diameter d at the superficial velocity U relative to the bed:
//   -dp/dz = 150 (1 - eps)^2 mu U / (eps^3 d^2) + 1.75 (1 - eps) rho U |U| / (eps^3 d),
// integrated here over the zone with the gas's own density, rho = p M / (R T) (isothermal ideal
// gas, the schema defaults of gas/vans: M = 0.029 kg/mol, T = 293.15 K, mu = 1.8e-5 Pa s, the
// outlet at 101325 Pa), at the mass flux that enters, rho_inlet U; the gas's weight rho g adds
// over the whole span. Nothing of vibrobed's code enters the reference.
//  - PorousZone.PressureDropIsErgunsAtEveryVelocity: the zone at rest, U = 0.05, 0.3 and 1 m/s
//    (the inertial term 4 %, 20 % and 46 % of the drop).
//  - PorousZone.MovingZoneFeelsTheRelativeVelocity: the zone follows a shaker, delta(t) = A sin(2
//    pi f t), A = 4 mm, f = 2 Hz (delta' up to 0.05 m/s). The gas displaced by the moving solid
//    (continuity across the zone's moving edge: eps_d (u - v) = U - v) gives the superficial slip
//    U - delta'(t), so the drop follows Ergun's equation at U - delta'(t): 25 % less at
//    delta' = +0.05 m/s, 25 % more at -0.05 m/s, than the fixed zone's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "framework/io/h5.hpp"
#include "tests/verification/pipeline_runs.hpp"

namespace vb {
namespace {

namespace fs = std::filesystem;

const std::string kPipeline = std::string(VIBROBED_SOURCE_DIR) + "/tests/verification/pipelines/porous_column.yaml";

// The pipeline's values.
constexpr double kEps = 0.45, kD = 4.9e-4, kZoneLo = 0.011, kZoneHi = 0.031;
constexpr double kSpanLo = 0.003, kSpanHi = 0.039, kTop = 0.04, kInletCell = 0.001;
constexpr double kMu = 1.8e-5, kMolar = 0.029, kT = 293.15, kPout = 101325.0, kG = 9.81, kR = 8.314462618;
constexpr double kAmplitude = 0.004, kFrequency = 2.0, kGasDt = 1.0e-4;

using testing::log_of;
using testing::Scratch;
using testing::series;

// `vibrobed run` of the column into `out` with `sets`, one thread; its output goes to out.log.
int run_column(const fs::path& out, const std::vector<std::string>& sets) { return testing::vibrobed_run(kPipeline, out, sets); }

double density(double p) { return p * kMolar / (kR * kT); }

// Ergun's -dp/dz at superficial velocity u (relative to the bed) and density rho.
double ergun_gradient(double u, double rho) {
  const double s = 1.0 - kEps, e3 = kEps * kEps * kEps;
  return 150.0 * s * s * kMu * u / (e3 * kD * kD) + 1.75 * s * rho * u * std::fabs(u) / (e3 * kD);
}

// p(kSpanLo) - p(kSpanHi) for inlet superficial velocity U with the zone moved by `shift` and
// moving at `v`: -dp/dz = rho g + (inside the zone) Ergun at the local superficial velocity
// relative to the zone, G / rho - v, with the mass flux G = rho(p at the inlet cell) U. RK4 from the
// outlet down; the inlet pressure (hence G) by fixed-point iteration.
double reference_drop(double U, double shift = 0.0, double v = 0.0) {
  const double lo = kZoneLo + shift, hi = kZoneHi + shift;
  double G = density(kPout) * U;
  double drop = 0.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    auto dpdz = [&](double z, double p) {
      const double rho = density(p);
      const double friction = z > lo && z < hi ? ergun_gradient(G / rho - v, rho) : 0.0;
      return -(rho * kG + friction);
    };
    // From the top face (p_out) down to kInletCell, recording p at the span's ends.
    const int steps = 40000;
    const double dz = (kTop - kInletCell) / steps;
    double p = kPout, z = kTop, p_hi = 0.0, p_lo = 0.0;
    for (int s = 0; s < steps; ++s) {
      const double k1 = dpdz(z, p), k2 = dpdz(z - dz / 2, p - dz / 2 * k1), k3 = dpdz(z - dz / 2, p - dz / 2 * k2),
                   k4 = dpdz(z - dz, p - dz * k3);
      p -= dz / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      z -= dz;
      if (std::fabs(z - kSpanHi) < dz / 2) p_hi = p;
      if (std::fabs(z - kSpanLo) < dz / 2) p_lo = p;
    }
    G = density(p) * U;
    drop = p_lo - p_hi;
  }
  return drop;
}

TEST(PorousZone, PressureDropIsErgunsAtEveryVelocity) {
  Scratch s("porous_ergun");
  for (double U : {0.05, 0.3, 1.0}) {
    char u[32];
    std::snprintf(u, sizeof u, "%g", U);
    SCOPED_TRACE(std::string("U = ") + u);
    const fs::path out = s.dir / (std::string("U") + u);
    ASSERT_EQ(run_column(out, {std::string("components.inlet.superficial_velocity=") + u}), 0) << log_of(out);
    const auto dp = series(out, "pressure_drop/zone");
    ASSERT_GE(dp.size(), 10u);
    const double expected = reference_drop(U);
    // Steady long before the end (the plenum fills within a few gas steps).
    const double measured = dp.back();
    std::printf("porous zone U = %.2f m/s: dp = %.3f Pa, Ergun %.3f Pa, error %.3f %%\n", U, measured, expected,
                100.0 * (measured / expected - 1.0));
    EXPECT_NEAR(measured / expected, 1.0, 2e-3);
    EXPECT_NEAR(dp[dp.size() - 2], measured, 1e-4 * measured) << "not steady";
  }
}

TEST(PorousZone, MovingZoneFeelsTheRelativeVelocity) {
  Scratch s("porous_moving");
  const double U = 0.2;
  const fs::path out = s.dir / "moving";
  ASSERT_EQ(run_column(out, {"components.inlet.superficial_velocity=0.2", "components.zone.motion=shaker", "run.end_time=0.3"}), 0)
      << log_of(out);
  const auto t = series(out, "pressure_drop/time");
  const auto dp = series(out, "pressure_drop/zone");
  ASSERT_EQ(t.size(), dp.size());
  const double w = 2.0 * std::numbers::pi * kFrequency;
  double worst = 0.0, lowest = 1e9, highest = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 0.01) continue;
    // The zone of the gas step ending at t[i] sits where the shaker was at its start.
    const double tb = t[i] - kGasDt;
    const double expected = reference_drop(U, kAmplitude * std::sin(w * tb), kAmplitude * w * std::cos(w * tb));
    worst = std::max(worst, std::fabs(dp[i] / expected - 1.0));
    const double fixed = reference_drop(U);
    lowest = std::min(lowest, dp[i] / fixed), highest = std::max(highest, dp[i] / fixed);
  }
  std::printf("moving porous zone: worst error against Ergun at U - delta'(t) %.3f %%; drop / fixed zone's %.3f ... %.3f\n",
              100.0 * worst, lowest, highest);
  // The zone's edges cross the 2 mm cells as it moves: the gas it displaces enters the faces of the
  // edge cells as a whole, where (P2) is exact only for a flux that is uniform over the zone.
  // Measured: within 1.2 %; the swing below is 25 %.
  EXPECT_LT(worst, 0.02);
  // The drop swings with the relative velocity (U -+ 0.05 m/s of 0.2 m/s), as the reference says.
  EXPECT_LT(lowest, 0.78);
  EXPECT_GT(highest, 1.22);
}

// Bad input is refused by `vibrobed check` (exit 2) with file:line:col and the key.
TEST(PorousZone, BadInputNamesTheKey) {
  Scratch s("porous_bad");
  struct Case {
    std::string set, expected;
  };
  const std::vector<Case> cases{
      {"components.zone.voidage=~", "porous_column.yaml:14:3: components.zone: give 'file' (the packing the zone stands in for) or all of"},
      {"components.zone.voidage=0.3", "components.zone.voidage: the zone's voidage 0.3 is below the void fraction floor 'minimum' (0.37)"},
      {"components.zone.z_range=[0.05, 0.06]",
       "components.zone.z_range: the zone z = [0.05, 0.06] m lies outside the gas grid z = [0, 0.04] m"},
      {"components.zone.z_range=[0.02, 0.01]", "components.zone.z_range: z_top must exceed z_bottom"},
      {"components.zone.file=missing.csv", "components.zone.file: particle file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.set);
    const fs::path log = s.dir / "check.log";
    const std::string cmd = "'" + std::string(VIBROBED_BINARY) + "' check '" + kPipeline + "' --set '" + c.set + "' > '" +
                            log.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::ifstream f(log);
    std::stringstream text;
    text << f.rdbuf();
    EXPECT_NE(text.str().find(c.expected), std::string::npos) << text.str();
  }
}

}  // namespace
}  // namespace vb
