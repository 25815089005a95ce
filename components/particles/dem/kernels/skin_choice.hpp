#pragma once
// The neighbour lists' skin chosen from what the last list cost and how fast the bed moved
// (issue 15). A larger skin keeps the lists longer but puts more pairs that do not touch into
// the pair loop at every step; a smaller one rebuilds more often. Per step, in units of one
// candidate tested in the pair loop,
//   cost(s) = C(s) + R(s) / N(s),
// with
//   C(s)  the candidates of a list built with skin s: straight through the two counts the last
//         build made, C at its skin s0 and C_half at s0 / 2 (the pairs in the shell
//         r_i + r_j < |x_i - x_j| < r_i + r_j + s grow about linearly with s for s << d);
//   N(s)  the steps a list lasts, s / u, with u = s0 / N0 the rate at which the last list used up
//         its skin (the rebuild test compares the reach of the displacements with the skin);
//   R(s)  the cost of a rebuild, rebuild_cost candidate tests per free particle at the default
//         skin (a tenth of the largest diameter d), scaled by the volume of the cells scanned,
//         (d + s)^3 (the grid's cell is d + s).
// Every input is a count, not a clock, so the choice (and with it the run) is the same on every
// machine and repeats bitwise. The step from s0 is limited to a factor max_change per rebuild, so
// one unusual interval cannot swing the skin, and the result stays in [s_min, s_max] (from the
// default skin, 0.1 d, up to 0.5 d).
// rebuild_cost = 400, from bench_dem_moving and bench_dem_peer (2026-12-22, AVX-512): one
// rebuild costs about 280 ns per particle and a candidate in the eight-wide pair loop about
// 1.6 ns, a ratio of about 175, but the optimum is flat: on the shaken bed (0.2 s) fixed skins of
// 1.5e-4, 1.8e-4 and 2.2e-4 m all gave 3.44-3.46e7 particle-steps/s on one thread, and the
// constants 200, 300 and 400 gave 3.53e7, 3.52e7, 3.50e7 (one thread) and 5.13e7, 5.18e7, 5.18e7
// (two), with the neighbour share 0.168, 0.150, 0.137 (one thread); on the bubbling bed 200 and
// 400 gave the same rates (2.55e7 one thread, 3.98e7 and 4.09e7 two) at shares 0.126 and 0.099;
// the settled peer scene ran 1-4 % slower with 400. The upper end is taken because a rebuild
// costs more wherever the solver does more at it: over ranks every rebuild migrates particles and
// rebuilds the ghost layers (issue 13). (60 before the eight-wide candidate test, 2026-12-17:
// 290-330 ns against 5-6 ns.)
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace vb::dem {

struct SkinObservation {
  double skin = 0.0;                 // s0, m: the skin of the list that just expired
  double steps = 0.0;                // N0: the steps it lasted
  double candidates = 0.0;           // C: its candidate pairs
  double candidates_half_skin = 0.0; // C_half: those within s0 / 2
  double free_particles = 0.0;
  double largest_diameter = 0.0;     // d, m
};

struct SkinModel {
  double rebuild_cost = 400.0;  // candidate tests per free particle per rebuild at s = d / 10
  // Bounds on s, as fractions of d. Never below the fixed default (0.1 d): in the settled peer
  // scene the model's thinner skin (0.05 d) rebuilt 1.7 times as often and ran 12 % slower on
  // one thread (bench_dem_peer), so thin shells save less than the model counts.
  double min_fraction = 0.1, max_fraction = 0.5;
  double max_change = 1.5;     // per rebuild
  int trials = 33;             // skins tried, geometrically spaced over the allowed range
};

// Cost per step (see the header) of a list with skin s, as the last list predicts it.
inline double skin_cost_per_step(const SkinObservation& o, const SkinModel& m, double s) {
  const double s0 = o.skin;
  const double slope = (o.candidates - o.candidates_half_skin) / (0.5 * s0);
  const double c = std::max(o.candidates_half_skin + slope * (s - 0.5 * s0), 0.0);
  const double d = o.largest_diameter;
  const double cells = std::pow((d + s) / (1.1 * d), 3.0);
  const double rebuild = m.rebuild_cost * o.free_particles * cells;
  const double lasts = std::max(o.steps * s / s0, 1.0);
  return c + rebuild / lasts;
}

// The skin for the next list: the cheapest of `trials` skins in [s0 / max_change, s0 * max_change]
// within the bounds (the first of equals, so the choice is reproducible). Returns s0 unchanged if
// the observation is unusable (no steps, no particles).
inline double choose_skin(const SkinObservation& o, const SkinModel& m = {}) {
  const double d = o.largest_diameter;
  if (!(o.skin > 0.0) || !(o.steps >= 1.0) || !(o.free_particles > 0.0) || !(d > 0.0)) return o.skin;
  const double lo = std::max(o.skin / m.max_change, m.min_fraction * d);
  const double hi = std::min(o.skin * m.max_change, m.max_fraction * d);
  if (!(lo < hi)) return std::clamp(o.skin, m.min_fraction * d, m.max_fraction * d);
  double best = lo, best_cost = skin_cost_per_step(o, m, lo);
  for (int k = 1; k < m.trials; ++k) {
    const double s = lo * std::pow(hi / lo, double(k) / double(m.trials - 1));
    const double cost = skin_cost_per_step(o, m, s);
    if (cost < best_cost) best = s, best_cost = cost;
  }
  return best;
}

}  // namespace vb::dem
