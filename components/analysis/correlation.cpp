#include "components/analysis/correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vb::analysis {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Values of the region's cells in row-major order.
std::vector<double> region_values(const Field2D& f, const CellBox& b) {
  std::vector<double> out;
  out.reserve(b.count());
  for (int k = b.k_begin; k < b.k_end; ++k)
    for (int i = b.i_begin; i < b.i_end; ++i) out.push_back(f(k, i));
  return out;
}

double median_step(std::span<const double> t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return nan;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  double m = d[d.size() / 2];
  if (d.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(d.begin(), d.begin() + d.size() / 2));
  }
  return m;
}
}  // namespace

double pearson(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    throw std::invalid_argument("pearson: " + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + " values");
  const std::size_t n = a.size();
  if (n < 2) return nan;
  // Means as first value + mean deviation from it: a uniform sample then has deviations of
  // exactly 0, and b = −a gives exactly negated deviations.
  const double a0 = a[0], b0 = b[0];
  double ma = 0.0, mb = 0.0, amax = 0.0, bmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ma += a[i] - a0;
    mb += b[i] - b0;
    amax = std::max(amax, std::abs(a[i]));
    bmax = std::max(bmax, std::abs(b[i]));
  }
  ma = a0 + ma / double(n);
  mb = b0 + mb / double(n);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double da = a[i] - ma, db = b[i] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  // Variation at the level of rounding (e.g. a field that is 1 everywhere but was averaged
  // to 0.9999999999999999 in places) carries no pattern: CC is undefined there.
  const double ra = 16 * std::numeric_limits<double>::epsilon() * amax;
  const double rb = 16 * std::numeric_limits<double>::epsilon() * bmax;
  if (!(saa > double(n) * ra * ra) || !(sbb > double(n) * rb * rb)) return nan;
  // sqrt of the product (not the product of square roots) keeps CC(a, a) exactly 1.
  const double cc = sab / std::sqrt(saa * sbb);
  return std::clamp(cc, -1.0, 1.0);
}

double correlation_coefficient(const Field2D& a, const Field2D& b, const Region& roi) {
  if (!a.same_grid(b)) throw std::invalid_argument("correlation_coefficient: fields on different grids");
  const CellBox box = cells_in(a, roi);
  if (box.empty()) throw std::invalid_argument("correlation_coefficient: no cell in the region");
  const auto va = region_values(a, box), vb = region_values(b, box);
  return pearson(va, vb);
}

CcResult correlation_protocol(std::span<const Field2D> frames, std::span<const double> times,
                              const CcProtocol& p) {
  if (frames.size() != times.size())
    throw std::invalid_argument("correlation_protocol: " + std::to_string(frames.size()) +
                                " frames but " + std::to_string(times.size()) + " times");
  if (!(p.lag > 0.0)) throw std::invalid_argument("correlation_protocol: lag must be > 0");
  if (!(p.t_end > p.t_start)) throw std::invalid_argument("correlation_protocol: t_end must be > t_start");
  if (p.segments < 1) throw std::invalid_argument("correlation_protocol: segments must be >= 1");
  if (p.match_tolerance < 0.0) throw std::invalid_argument("correlation_protocol: match_tolerance < 0");
  for (std::size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1]))
      throw std::invalid_argument("correlation_protocol: times not strictly increasing at frame " +
                                  std::to_string(i));
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (!frames[i].same_grid(frames[0]))
      throw std::invalid_argument("correlation_protocol: frame " + std::to_string(i) +
                                  " is not on frame 0's grid");

  CcResult r;
  const double seg_len = (p.t_end - p.t_start) / p.segments;
  for (int s = 0; s < p.segments; ++s)
    r.segments.push_back({p.t_start + s * seg_len, p.t_start + (s + 1) * seg_len, 0, nan});
  if (frames.empty()) {
    r.summary = describe({});
    return r;
  }
  const CellBox box = cells_in(frames[0], p.roi);
  if (box.empty()) throw std::invalid_argument("correlation_protocol: no cell in the region");

  // Times read back from files are rarely exact: a frame written at 2.0 s may read 1.9999999.
  // Window edges and segment boundaries therefore get a slack far below any sampling interval.
  std::vector<std::size_t> in;  // frames in the window
  {
    const double rough = median_step(times);
    const double slack = std::isnan(rough) ? 1e-9 : 1e-6 * rough;
    for (std::size_t i = 0; i < times.size(); ++i)
      if (times[i] >= p.t_start - slack && times[i] <= p.t_end + slack) in.push_back(i);
    r.frames_in_window = in.size();
    std::vector<double> tw;
    for (auto i : in) tw.push_back(times[i]);
    const double step = median_step(tw);
    r.match_tolerance_used = p.match_tolerance > 0.0 ? p.match_tolerance
                             : std::isnan(step)      ? 0.0
                                                     : 0.5 * step;
    const double eps = std::isnan(step) ? 1e-9 : 1e-6 * step;

    // Region values once per frame; a frame with no variance in the region makes CC undefined.
    std::vector<std::vector<double>> vals(in.size());
    for (std::size_t n = 0; n < in.size(); ++n) vals[n] = region_values(frames[in[n]], box);

    for (std::size_t n = 0; n < in.size(); ++n) {
      const double t = tw[n], target = t + p.lag;
      if (target > p.t_end + eps) continue;  // no partner expected inside the window
      const auto it = std::lower_bound(tw.begin(), tw.end(), target);
      std::size_t best = tw.size();
      if (it != tw.end()) best = std::size_t(it - tw.begin());
      if (it != tw.begin()) {
        const std::size_t prev = std::size_t(it - tw.begin()) - 1;
        if (best == tw.size() || target - tw[prev] <= tw[best] - target) best = prev;
      }
      if (best == tw.size() || best == n ||
          std::abs(tw[best] - target) > r.match_tolerance_used + eps) {
        ++r.skipped_no_partner;
        continue;
      }
      const double cc = pearson(vals[n], vals[best]);
      if (std::isnan(cc)) {
        ++r.skipped_degenerate;
        continue;
      }
      int seg = int(std::floor((t - p.t_start + eps) / seg_len));
      seg = std::clamp(seg, 0, p.segments - 1);
      r.pairs.push_back({in[n], in[best], t, tw[best], cc, seg});
    }
  }

  std::vector<double> sum(p.segments, 0.0);
  for (const auto& pr : r.pairs) {
    sum[pr.segment] += pr.cc;
    ++r.segments[pr.segment].pairs;
  }
  std::vector<double> means;
  for (int s = 0; s < p.segments; ++s) {
    auto& seg = r.segments[s];
    if (seg.pairs == 0) continue;
    seg.mean = sum[s] / double(seg.pairs);
    means.push_back(seg.mean);
  }
  r.summary = describe(means);
  return r;
}

}  // namespace vb::analysis
