#include "components/particles/dem/damping_calibration.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace vb::dem {

HertzImpact hertz_impact_for_beta(double beta, double h) {
  const double c = std::sqrt(5.0) * std::abs(beta);
  // Force per unit non-dimensional mass; x^{3/2} and x^{1/4} through sqrt for speed.
  auto acc = [c](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double s = std::sqrt(x);
    const double f = x * s + c * std::sqrt(s) * v;
    return f > 0.0 ? -f : 0.0;
  };
  double x = 0.0, v = 1.0, t = 0.0;
  for (long k = 0; k < 100000000L; ++k) {
    // Once the clamped force vanishes on the way out it stays zero (x^{3/2} falls faster than
    // x^{1/4} at constant speed), so the rebound speed is known.
    if (v < 0.0 && acc(x, v) == 0.0) return {-v, t + x / -v};
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, k2x);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, k3x);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, k4x);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (xn <= 0.0 && t > 0.0) {
      // Left the contact within this step: interpolate the crossing linearly.
      const double s = x / (x - xn);
      return {-(v + s * (vn - v)), t + s * h};
    }
    x = xn;
    v = vn;
    t += h;
  }
  throw std::runtime_error("hertz_impact_for_beta: the impact did not end");
}

namespace {
double solve_damping_ratio(double restitution) {
  // e(beta) falls monotonically as |beta| grows; bracket, then bisect.
  double lo = 0.0, hi = 1.0;
  while (hertz_impact_for_beta(-hi).restitution > restitution) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e6) throw std::runtime_error("calibrated_damping_ratio: no bracket");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double e = hertz_impact_for_beta(-mid).restitution;
    if (std::abs(e - restitution) < 1e-10) return -mid;
    (e > restitution ? lo : hi) = mid;
  }
  return -0.5 * (lo + hi);
}
}  // namespace

double calibrated_damping_ratio(double restitution) {
  if (!(restitution > 0.0) || restitution > 1.0)
    throw std::invalid_argument("calibrated_damping_ratio: restitution must lie in (0, 1]");
  if (restitution == 1.0) return 0.0;
  // The map e -> beta is universal; solve each e once per process.
  static std::mutex mutex;
  static std::map<double, double> solved;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = solved.find(restitution);
  if (it == solved.end()) it = solved.emplace(restitution, solve_damping_ratio(restitution)).first;
  return it->second;
}

}  // namespace vb::dem
