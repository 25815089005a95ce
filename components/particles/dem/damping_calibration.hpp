#pragma once
// Set-up calibration of the normal damping ratio so that a Hertz contact with Tsuji-form
// damping (kernels/viscous_damping.hpp) realises the requested coefficient of restitution.
//
// With delta = delta* x, t = (delta*/v0) tau and delta* = (m* v0^2 / (4/3 E* sqrt(R*)))^{2/5},
// the damped, non-attractive Hertz impact becomes
//   x'' = -max(0, x^{3/2} + sqrt(5) |beta| x^{1/4} x'),   x(0) = 0, x'(0) = 1,
// so the rebound speed e = -x'(exit) depends on beta alone (not on v0, E*, R*, m*). It is
// integrated with classical RK4 and beta is found by bisection on this monotone map.
namespace vb::dem {

struct HertzImpact {
  double restitution = 1.0;  // -x'(exit)
  double duration = 0.0;     // non-dimensional contact time, in units of delta*/v0
};

// The non-dimensional impact for a given beta (<= 0, as from damping_ratio_from_restitution).
HertzImpact hertz_impact_for_beta(double beta, double step = 1e-4);

// The beta whose realised restitution is `restitution` (0 < e <= 1), to |de| < 1e-9.
double calibrated_damping_ratio(double restitution);

}  // namespace vb::dem
