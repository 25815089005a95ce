// Gas-phase physics kernels: equation of state, drag laws, Ergun, interpolation and filter
// weights, TVD limiters. Each expected value comes from an independent source named beside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "components/coupling/kernels/drag.hpp"
#include "components/gas/kernels/ergun.hpp"
#include "components/gas/kernels/ideal_gas.hpp"
#include "components/coupling/kernels/interpolation.hpp"
#include "components/gas/kernels/tvd.hpp"

using namespace vb::gas;

namespace {
constexpr double mu = 1.8e-5;
constexpr double d = 5e-4;
}  // namespace

TEST(GasKernels, IdealGasDensityOfAir) {
  // 101325 * 0.029 / (8.314462618 * 293.15) = 1.205565 kg/m^3 (hand calculation); handbook
  // air at 20 C and 1 atm: 1.204 kg/m^3 with M = 28.96 g/mol.
  EXPECT_NEAR(ideal_gas_density(101325.0, 0.029, 293.15), 1.205565, 1e-6);
  GasProperties g;
  EXPECT_NEAR(ideal_gas_density(2e5, g), 2e5 * g.compressibility(), 1e-12);
  EXPECT_NEAR(1.0 / std::sqrt(g.compressibility()), 289.9, 0.1);  // isothermal speed of sound
}

TEST(GasKernels, WenYuStokesLimitIsStokesDrag) {
  // Stokes: F = 3 pi mu d u, so beta = F / (V_p u) = 18 mu / d^2 for a lone sphere (eps = 1).
  EXPECT_NEAR(beta_wen_yu(1.0, 1.2, d, 0.0, mu), 18.0 * mu / (d * d), 1e-9);
  EXPECT_NEAR(beta_gidaspow(1.0, 1.2, d, 1e-12, mu), 18.0 * mu / (d * d), 1e-4);
  EXPECT_TRUE(std::isfinite(beta_di_felice(1.0, 1.2, d, 0.0, mu)));
}

TEST(GasKernels, SchillerNaumannDragCoefficient) {
  // Schiller & Naumann (1933): C_D(Re = 100) = 0.24 (1 + 0.15 * 100^0.687) = 1.0917 (hand).
  EXPECT_NEAR(schiller_naumann_cd_re(100.0) / 100.0, 1.0917, 1e-4);
  EXPECT_NEAR(schiller_naumann_cd_re(2000.0) / 2000.0, 0.44, 1e-12);  // Newton regime
  // The two branches nearly meet at Re = 1000 (0.4385 vs 0.44).
  EXPECT_NEAR(schiller_naumann_cd_re(1000.0) / 1000.0, 0.44, 2e-3);
}

TEST(GasKernels, GidaspowBranchesFollowPaperEquation9) {
  const double rho = 1.2, slip = 0.5;
  // eps > 0.8: the dilute branch, 3/4 C_D rho |slip| eps^-1.65 / d with C_D at Re = rho eps d slip
  // / mu.
  const double eps = 0.9;
  const double re = rho * eps * d * slip / mu;
  const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
  EXPECT_NEAR(beta_gidaspow(eps, rho, d, slip, mu),
              0.75 * cd * rho * slip * std::pow(eps, -1.65) / d, 1e-8);
  EXPECT_DOUBLE_EQ(beta_gidaspow(eps, rho, d, slip, mu), beta_wen_yu(eps, rho, d, slip, mu));
  // eps <= 0.8: Ergun branch.
  const double e2 = 0.5;
  EXPECT_NEAR(beta_gidaspow(e2, rho, d, slip, mu),
              150.0 * (1 - e2) * mu / (e2 * d * d) + 1.75 * rho * slip / d, 1e-8);
  EXPECT_EQ(drag_beta(DragLaw::gidaspow, e2, rho, d, slip, mu),
            beta_gidaspow(e2, rho, d, slip, mu));
}

TEST(GasKernels, ErgunHandValue) {
  // U = 0.1 m/s, eps = 0.4, d = 0.5 mm, mu = 1.8e-5, rho = 1.2:
  // 150 * 0.36 * 1.8e-5 * 0.1 / (0.064 * 2.5e-7) = 6075 and 1.75 * 0.6 * 1.2 * 0.01 / (0.064 *
  // 5e-4) = 393.75 Pa/m (hand).
  EXPECT_NEAR(ergun_pressure_gradient(0.1, 0.4, 1.2, d, mu), 6468.75, 1e-8);
  EXPECT_NEAR(ergun_pressure_gradient(-0.1, 0.4, 1.2, d, mu), -6468.75, 1e-8);
}

TEST(GasKernels, GidaspowDenseBranchGivesErgunForAFixedBed) {
  // Gas momentum in a fixed bed: eps dp/dz = -(1 - eps) beta u_g with u_g = U / eps, so
  // -dp/dz = (1 - eps) beta U / eps^2 must equal Ergun (1952).
  for (double eps : {0.37, 0.4, 0.5, 0.7}) {
    for (double U : {0.05, 0.1, 0.2, 0.3}) {
      const double beta = beta_gidaspow(eps, 1.2, d, U / eps, mu);
      EXPECT_NEAR((1 - eps) * beta * U / (eps * eps), ergun_pressure_gradient(U, eps, 1.2, d, mu),
                  1e-9 * ergun_pressure_gradient(U, eps, 1.2, d, mu));
    }
  }
}

TEST(GasKernels, DiFeliceSingleSphereAndExponent) {
  // Dallavalle's C_D0 = (0.63 + 4.8/sqrt(Re))^2 at Re = 100: 1.2321; at eps = 1 beta is
  // 3/4 C_D0 rho slip / d.
  const double rho = 1.2;
  const double slip = 100.0 * mu / (rho * d);  // Re = 100 at eps = 1
  EXPECT_NEAR(beta_di_felice(1.0, rho, d, slip, mu), 0.75 * 1.2321 * rho * slip / d, 1e-6);
  // chi = 3.7 - 0.65 = 3.05 at log10 Re = 1.5: beta = 3/4 C_D0 rho eps^(2 - chi) slip / d.
  const double eps = 0.6;
  const double re = std::pow(10.0, 1.5);
  const double s2 = re * mu / (rho * eps * d);
  const double cd0 = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  EXPECT_NEAR(beta_di_felice(eps, rho, d, s2, mu),
              0.75 * cd0 * rho * std::pow(eps, 2 - 3.05) * s2 / d,
              1e-8 * beta_di_felice(eps, rho, d, s2, mu));
}

// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489, eq. 12, evaluated by hand (with the
// definitions of drag.hpp: phi = 1 - eps, Re = rho eps d |slip| / mu, beta = 18 mu eps F / d^2).
// phi = 0.4, Re = 50: 10 phi/eps^2 = 11.1111, eps^2 (1 + 1.5 sqrt(phi)) = 0.70153; inertial
// 0.413 * 50 / (24 * 0.36) = 2.39005 times (1/0.6 + 0.72 + 8.4 * 50^-0.343 = 4.58218) over
// (1 + 10^1.2 * 50^-1.3 = 1.09809) = 9.97335; F = 21.7865.
TEST(GasKernels, BeetstraFollowsPublishedEquation12) {
  const double rho = 1.2;
  auto slip_for = [&](double eps, double re) { return re * mu / (rho * eps * d); };
  struct Case {
    double eps, re, f;
  };
  const Case cases[] = {{0.6, 50.0, 21.7865},   // the case worked above
                        {0.4, 0.0, 37.8459},    // 10 * 0.6 / 0.16 + 0.16 * (1 + 1.5 sqrt(0.6))
                        {0.4, 10.0, 41.1945},
                        {0.9, 100.0, 8.55375},
                        {1.0, 100.0, 5.27225}};  // lone sphere: 1 + 0.413*100/24 (1 + 8.4*100^-0.343)/1.1
  for (const Case& c : cases) {
    const double beta = beta_beetstra(c.eps, rho, d, slip_for(c.eps, c.re), mu);
    EXPECT_NEAR(beta / (18.0 * mu * c.eps / (d * d)), c.f, 2e-5 * c.f) << c.eps << " " << c.re;
    EXPECT_EQ(drag_beta(DragLaw::beetstra, c.eps, rho, d, slip_for(c.eps, c.re), mu), beta);
  }
  // Stokes limit of a lone sphere (phi = 0, Re -> 0): beta = 18 mu / d^2.
  EXPECT_NEAR(beta_beetstra(1.0, rho, d, 0.0, mu), 18.0 * mu / (d * d), 1e-9);
  // Continuous as Re -> 0 (the inertial term's Re^-0.343 must not blow up).
  EXPECT_NEAR(beta_beetstra(0.4, rho, d, 1e-12, mu), beta_beetstra(0.4, rho, d, 0.0, mu),
              1e-6 * beta_beetstra(0.4, rho, d, 0.0, mu));
  // A packed bed of the paper's particles: above Ergun by 10-20 % over U = 0.05-0.3 m/s (hand:
  // 1.175 at 0.05, 1.104 at 0.3), as expected: its Stokes part 10 phi/eps^2 is Carman-Kozeny's 180
  // where Ergun's fit to experiments has 150.
  for (double U : {0.05, 0.1, 0.2, 0.3}) {
    const double eps = 0.4;
    const double dpdz = (1 - eps) * beta_beetstra(eps, rho, d, U / eps, mu) * U / (eps * eps);
    const double ratio = dpdz / ergun_pressure_gradient(U, eps, rho, d, mu);
    EXPECT_GT(ratio, 1.09) << U;
    EXPECT_LT(ratio, 1.19) << U;
  }
}

TEST(GasKernels, LinearAndTrilinearWeightsReproduceLinearFunctions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 7.0);
  for (int n = 0; n < 100; ++n) {
    const double sx = u(rng), sy = u(rng), sz = u(rng);
    const TrilinearWeights t = trilinear_weights(sx, sy, sz);
    auto f = [](double x, double y, double z) { return 1.5 + 2.0 * x - 0.5 * y + 3.0 * z; };
    double v = 0.0, wsum = 0.0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) {
          v += t.weight(a, b, c) * f(t.first[0] + a, t.first[1] + b, t.first[2] + c);
          wsum += t.weight(a, b, c);
        }
    EXPECT_NEAR(wsum, 1.0, 1e-14);
    EXPECT_NEAR(v, f(sx, sy, sz), 1e-12);
  }
}

TEST(GasKernels, BoxFilterFractionsAreExactOverlaps) {
  double fr[8];
  int first = 0;
  // Filter [0.9, 1.4] mm on 1 mm cells: 0.1/0.5 in cell 0, 0.4/0.5 in cell 1.
  int n = box_filter_fractions(1.15e-3, 0.5e-3, 1e-3, first, fr, 8);
  ASSERT_EQ(n, 2);
  EXPECT_EQ(first, 0);
  EXPECT_NEAR(fr[0], 0.2, 1e-12);
  EXPECT_NEAR(fr[1], 0.8, 1e-12);
  // Wholly inside one cell.
  n = box_filter_fractions(1.5e-3, 0.5e-3, 1e-3, first, fr, 8);
  ASSERT_EQ(n, 1);
  EXPECT_EQ(first, 1);
  // Centroid deposition.
  n = box_filter_fractions(2.7e-3, 0.0, 1e-3, first, fr, 8);
  ASSERT_EQ(n, 1);
  EXPECT_EQ(first, 2);
  // A filter wider than the cells; fractions sum to one to round-off.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5e-3, 5e-3), w(1e-5, 4e-3);
  for (int k = 0; k < 1000; ++k) {
    const double width = w(rng);
    const int m = box_filter_max_cells(width, 1e-3);
    n = box_filter_fractions(u(rng), width, 1e-3, first, fr, 8);
    ASSERT_LE(n, m);
    double s = 0.0;
    for (int q = 0; q < n; ++q) {
      EXPECT_GE(fr[q], -1e-15);
      s += fr[q];
    }
    EXPECT_NEAR(s, 1.0, 1e-14);
  }
}

TEST(GasKernels, LimitersAreSecondOrderAndBounded) {
  for (auto s : {ConvectionScheme::van_leer, ConvectionScheme::smart, ConvectionScheme::minmod}) {
    EXPECT_DOUBLE_EQ(limiter(s, 1.0), 1.0);
    // Linear data on a uniform grid: the face value is the midpoint.
    EXPECT_NEAR(limited_face_value(s, 1.0, 2.0, 3.0), 2.5, 1e-15);
    // A local extremum falls back to upwind.
    EXPECT_DOUBLE_EQ(limited_face_value(s, 3.0, 2.0, 3.0), 2.0);
    // Normalised-variable boundedness (Leonard 1988; Gaskell & Lau 1988): for
    // 0 <= phi~_C <= 1 the face value lies in [phi~_C, 1].
    for (double pc = 0.0; pc <= 1.0; pc += 0.01) {
      const double f = limited_face_value(s, 0.0, pc, 1.0);
      EXPECT_GE(f, pc - 1e-15);
      EXPECT_LE(f, 1.0 + 1e-15);
    }
  }
  // SMART's middle branch is QUICK: 3/8 phi_D + 6/8 phi_C - 1/8 phi_U (Leonard 1979).
  EXPECT_NEAR(limited_face_value(ConvectionScheme::smart, 0.0, 0.5, 0.8),
              3.0 / 8 * 0.8 + 6.0 / 8 * 0.5, 1e-15);
  EXPECT_EQ(limited_face_value(ConvectionScheme::upwind, 0.0, 0.5, 0.8), 0.5);
}

namespace vb::gas {
namespace {

// The case files' square filter (0.5 mm on 2 mm cells = half width 0.125 in lattice units):
// the node's own value away from a dual-cell face, a linear blend within the half width of one.
// Reference: the fraction of [s - hw, s + hw] in each dual cell [n - 1/2, n + 1/2], by hand.
TEST(GasKernels, SquareFilterWeightsAreTheFilterFractions) {
  const double hw = 0.125;
  auto check = [&](double s, int first, double w0) {
    const LinearWeights l = square_filter_weights(s, hw);
    EXPECT_EQ(l.first, first) << s;
    EXPECT_NEAR(l.w[0], w0, 1e-15) << s;
    EXPECT_NEAR(l.w[0] + l.w[1], 1.0, 1e-15) << s;
  };
  check(3.0, 3, 1.0);    // at a node: all its own
  check(3.3, 3, 1.0);    // 0.2 from the face at 3.5, farther than hw
  check(3.45, 3, 0.7);   // [3.325, 3.575]: 0.175 of 0.25 below the face
  check(3.5, 3, 0.5);    // on the face: half and half
  check(3.55, 3, 0.3);   // [3.425, 3.675]: 0.075 of 0.25 below the face
  check(-0.4, -1, 0.1);  // [-0.525, -0.275]: 0.025 of 0.25 in the dual cell of node -1
  EXPECT_EQ(square_filter_weights(2.7, 0.0).w[0], 1.0);  // zero width: nearest node
  EXPECT_EQ(square_filter_weights(2.7, 0.0).first, 3);
}

}  // namespace
}  // namespace vb::gas

TEST(GasKernels, PositivePowerMatchesStdPow) {
  // The drag laws' powers as exp(y ln x) (kernels/drag.hpp) against std::pow over the ranges the
  // coupling meets: eps in [0.3, 1] (the floor is 0.37) and Re in [0, 1e3].
  double worst = 0.0;
  auto rel = [&](double a, double b) { worst = std::max(worst, std::fabs(a - b) / std::fabs(b)); };
  for (int i = 0; i <= 20000; ++i) {
    const double eps = 0.3 + 0.7 * i / 20000.0;
    rel(positive_power(eps, -2.65), std::pow(eps, -2.65));
    for (double y : {-2.7, -2.4, -2.05, 0.35}) rel(positive_power(eps, y), std::pow(eps, y));  // Di Felice's 1 - chi
    const double re = 1e3 * std::pow(i / 20000.0, 3.0);  // dense near 0
    if (re > 0.0) {
      rel(positive_power(re, 0.687), std::pow(re, 0.687));
      rel(positive_power(re, -0.343), std::pow(re, -0.343));
      rel(positive_power(re, 1.9), std::pow(re, 1.9));  // Beetstra's Re^a, a up to 1.9 at phi = 0.7
    }
  }
  std::printf("[gas] exp(y ln x) against std::pow: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(positive_power(0.0, 0.687), 0.0);
  EXPECT_EQ(schiller_naumann_cd_re(0.0), 24.0);
}

TEST(GasKernels, DragLawsMatchTheirStdPowForms) {
  // Each law against its formula written with std::pow (the form before exp(y ln x)): the same
  // to round-off over eps in [0.3, 1], Re in [0, 1e3].
  const double rho = 1.2;
  double worst = 0.0;
  for (int i = 0; i <= 140; ++i)
    for (int j = 0; j <= 100; ++j) {
      const double eps = 0.3 + 0.7 * i / 140.0;
      const double slip = (j == 0 ? 0.0 : 1e3 * std::pow(j / 100.0, 3.0)) * mu / (rho * eps * d);
      const double re = particle_reynolds(eps, rho, d, slip, mu);  // as the laws compute it
      const double sn = re > 1000.0 ? 0.44 * re : 24.0 * (1.0 + 0.15 * std::pow(re, 0.687));
      const double wen_yu = 0.75 * sn * mu * std::pow(eps, -2.65) / (d * d);
      const double sre = std::sqrt(re), lg = re > 0.0 ? std::log10(re) : -300.0;
      const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - lg) * (1.5 - lg));
      const double di_felice = 0.75 * (0.63 * sre + 4.8) * (0.63 * sre + 4.8) * mu * std::pow(eps, 1.0 - chi) / (d * d);
      const double phi = 1.0 - eps;
      double f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
      if (re > 0.0) {
        const double ra = std::pow(re, 0.5 * (1.0 + 4.0 * phi));
        f += 0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * phi * eps + 8.4 * std::pow(re, -0.343)) * ra /
             (ra + std::pow(10.0, 3.0 * phi));
      }
      const double beetstra = 18.0 * mu * eps * f / (d * d);
      for (auto [a, b] : {std::pair{beta_wen_yu(eps, rho, d, slip, mu), wen_yu},
                          std::pair{beta_di_felice(eps, rho, d, slip, mu), di_felice},
                          std::pair{beta_beetstra(eps, rho, d, slip, mu), beetstra}})
        worst = std::max(worst, std::fabs(a - b) / b);
    }
  std::printf("[gas] drag laws against their std::pow forms: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-14);
}
