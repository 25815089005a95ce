// The kernels of distributor/porous (components/distributor/kernels/porous_zone.hpp) against
// values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "components/distributor/kernels/porous_zone.hpp"

namespace vb::distributor {
namespace {

TEST(PorousZoneKernels, CoveredFraction) {
  EXPECT_DOUBLE_EQ(covered_fraction(0.0, 2.0, 1.0, 5.0), 0.5);     // the zone's bottom edge mid-cell
  EXPECT_DOUBLE_EQ(covered_fraction(2.0, 4.0, 1.0, 5.0), 1.0);     // inside
  EXPECT_DOUBLE_EQ(covered_fraction(4.0, 6.0, 1.0, 5.0), 0.5);     // the top edge
  EXPECT_DOUBLE_EQ(covered_fraction(0.0, 4.0, 1.0, 2.0), 0.25);    // a zone thinner than the cell
  EXPECT_DOUBLE_EQ(covered_fraction(6.0, 8.0, 1.0, 5.0), 0.0);     // above
  EXPECT_DOUBLE_EQ(covered_fraction(-2.0, 0.0, 0.0, 5.0), 0.0);    // touching only
}

TEST(PorousZoneKernels, VoidFractionAddsTheZonesSolid) {
  // eps = eps_particles - c (1 - eps_d): 1 - 0.5 * 0.6.
  EXPECT_DOUBLE_EQ(zone_void_fraction(1.0, 0.5, 0.4, 0.37), 0.7);
  // A cell half zone, with bed particles filling 0.2 of it besides: 0.8 - 0.3.
  EXPECT_DOUBLE_EQ(zone_void_fraction(0.8, 0.5, 0.4, 0.37), 0.5);
  // Never below the floor: 0.5 - 0.6 -> 0.37.
  EXPECT_DOUBLE_EQ(zone_void_fraction(0.5, 1.0, 0.4, 0.37), 0.37);
}

// Ergun (1952) at eps = 0.4, d = 0.5 mm, mu = 1.8e-5 Pa s, rho = 1.2 kg/m^3, U = 0.2 m/s:
//   viscous   150 * 0.6^2 * 1.8e-5 * 0.2 / (0.4^3 * (5e-4)^2) = 1.944e-4 / 1.6e-8 = 12150 Pa/m,
//   inertial  1.75 * 0.6 * 1.2 * 0.2^2 / (0.4^3 * 5e-4)       = 0.0504 / 3.2e-5  =  1575 Pa/m,
// -dp/dz = 13725 Pa/m. With Gidaspow's dense branch at the interstitial slip u = U / eps = 0.5 m/s,
//   beta = 150 * 0.6 * 1.8e-5 / (0.4 * 2.5e-7) + 1.75 * 1.2 * 0.5 / 5e-4 = 16200 + 2100 = 18300,
//   K = (1 - eps) beta = 10980 kg/(m^3 s), and -dp/dz = K u / eps = 10980 * 0.5 / 0.4 = 13725 Pa/m.
constexpr double kEps = 0.4, kD = 5e-4, kMu = 1.8e-5, kRho = 1.2, kU = 0.2;

TEST(PorousZoneKernels, InsideTheZoneTheExchangeIsErgun) {
  const double u = kU / kEps;
  const double K = zone_exchange_coefficient(gas::DragLaw::gidaspow, 1.0, kEps, kD, kEps, kRho, kMu, u);
  EXPECT_NEAR(K, 10980.0, 1e-9 * 10980.0);
  EXPECT_NEAR(K * u / kEps, 13725.0, 1e-9 * 13725.0);
  // Half the face's control volume covered: half the coefficient.
  EXPECT_NEAR(zone_exchange_coefficient(gas::DragLaw::gidaspow, 0.5, kEps, kD, kEps, kRho, kMu, u), 5490.0, 1e-9 * 5490.0);
  EXPECT_EQ(zone_exchange_coefficient(gas::DragLaw::gidaspow, 0.0, kEps, kD, kEps, kRho, kMu, u), 0.0);
}

// On a face at the zone's edge the gas solver's face void fraction is the mean of a zone cell and
// a clear one, eps_f = (0.4 + 1) / 2 = 0.7, and the interstitial velocity there U / eps_f =
// 0.285714 m/s. (P2) must still give eps_f times Ergun's gradient at the same superficial U:
// K u_f = eps_f * 13725 Pa/m, i.e. K = 0.7 * 13725 / 0.285714 = 33626.25 = 1.75^2 * 10980.
TEST(PorousZoneKernels, AtTheZonesEdgeTheSuperficialSlipIsKept) {
  const double eps_f = 0.7, u_f = kU / eps_f;
  const double K = zone_exchange_coefficient(gas::DragLaw::gidaspow, 1.0, kEps, kD, eps_f, kRho, kMu, u_f);
  EXPECT_NEAR(K, 33626.25, 1e-9 * 33626.25);
  EXPECT_NEAR(K * u_f / eps_f, 13725.0, 1e-9 * 13725.0);
}

// A zone moving at v = 0.1 m/s under gas at u = 0.5 m/s: the slip |u - v| = 0.4 m/s, superficial
// 0.16 m/s. Ergun at U = 0.16: 12150 * 0.8 + 1575 * 0.64 = 9720 + 1008 = 10728 Pa/m, so
// K = 10728 * 0.4 / 0.4 = 10728 kg/(m^3 s) (K (u - v) = eps (-dp/dz)).
TEST(PorousZoneKernels, AMovingZoneDragsWithTheRelativeVelocity) {
  const double K = zone_exchange_coefficient(gas::DragLaw::gidaspow, 1.0, kEps, kD, kEps, kRho, kMu, 0.4);
  EXPECT_NEAR(K, 10728.0, 1e-9 * 10728.0);
}

// Above eps = 0.8 Gidaspow is Wen-Yu, through the same drag_beta the coupling calls.
TEST(PorousZoneKernels, TheCouplingsDragLawDecides) {
  const double eps = 0.85, u = 0.3;
  EXPECT_DOUBLE_EQ(zone_exchange_coefficient(gas::DragLaw::gidaspow, 1.0, eps, kD, eps, kRho, kMu, u),
                   (1.0 - eps) * gas::beta_wen_yu(eps, kRho, kD, u, kMu));
  EXPECT_DOUBLE_EQ(zone_exchange_coefficient(gas::DragLaw::beetstra, 1.0, kEps, kD, kEps, kRho, kMu, u),
                   (1.0 - kEps) * gas::beta_beetstra(kEps, kRho, kD, u, kMu));
}

// Two spheres, d = 1 mm and 2 mm, in 1e-8 m^3: solid pi/6 (1e-9 + 8e-9) = 4.712389e-9 m^3, voidage
// 1 - 0.4712389 = 0.5287611; d_32 = (1 + 8) e-9 / ((1 + 4) e-6) = 1.8 mm.
TEST(PorousZoneKernels, PackingZone) {
  const std::vector<double> d{1e-3, 2e-3};
  const PackingZone z = packing_zone(d, 1e-8);
  EXPECT_NEAR(z.voidage, 0.52876110196, 1e-10);
  EXPECT_NEAR(z.sauter_diameter, 1.8e-3, 1e-15);
}

}  // namespace
}  // namespace vb::distributor
