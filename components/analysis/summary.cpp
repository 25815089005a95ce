#include "components/analysis/summary.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace vb::analysis {

namespace {
void check_key(std::string_view key) {
  if (key.empty()) throw std::invalid_argument("Summary: empty key");
  for (char c : key)
    if (c == ':' || c == ' ' || c == '\t' || c == '\n' || c == '\r')
      throw std::invalid_argument("Summary: key '" + std::string(key) +
                                  "' holds whitespace or ':'");
}
std::string join(std::string_view a, std::string_view b) {
  std::string s(a);
  s += '.';
  s += b;
  return s;
}
}  // namespace

void Summary::add(std::string_view key, double value) { add(key, std::string_view(format_number(value))); }

void Summary::add(std::string_view key, long long value) {
  add(key, std::string_view(std::to_string(value)));
}

void Summary::add(std::string_view key, std::string_view value) {
  check_key(key);
  if (value.find_first_of("\r\n") != std::string_view::npos)
    throw std::invalid_argument("Summary: value of '" + std::string(key) + "' holds a line break");
  entries_.emplace_back(std::string(key), std::string(value));
}

void Summary::add(std::string_view key, const Stats& st, std::string_view unit) {
  const std::string k(key), u(unit);
  add(join(k, "count"), st.count);
  add(join(k, "mean") + u, st.mean);
  add(join(k, "std_sample") + u, st.std_sample);
  add(join(k, "std_population") + u, st.std_population);
  add(join(k, "min") + u, st.min);
  add(join(k, "max") + u, st.max);
}

std::string Summary::text() const {
  std::string out;
  for (const auto& [k, v] : entries_) {
    out += k;
    out += ": ";
    out += v;
    out += '\n';
  }
  return out;
}

void Summary::write(const std::filesystem::path& path) const {
  std::ofstream f(path, std::ios::trunc);
  if (!f) throw std::runtime_error("Summary: cannot open " + path.string());
  f << text();
  if (!f) throw std::runtime_error("Summary: cannot write " + path.string());
}

namespace {
// The region of interest, as both analyses report it.
void add_roi(Summary& s, const std::string& k, const Region& roi) {
  s.add(join(k, "roi.z_min_m"), roi.z_min);
  s.add(join(k, "roi.z_max_m"), roi.z_max);
  s.add(join(k, "roi.x_min_m"), roi.x_min);
  s.add(join(k, "roi.x_max_m"), roi.x_max);
}
}  // namespace

void add_correlation(Summary& s, const CcResult& r, const CcProtocol& p, std::string_view prefix) {
  const std::string k(prefix);
  s.add(join(k, "lag_s"), p.lag);
  s.add(join(k, "t_start_s"), p.t_start);
  s.add(join(k, "t_end_s"), p.t_end);
  add_roi(s, k, p.roi);
  s.add(join(k, "match_tolerance_s"), r.match_tolerance_used);
  s.add(join(k, "frames_in_window"), r.frames_in_window);
  s.add(join(k, "pairs"), r.pairs.size());
  s.add(join(k, "skipped_no_partner"), r.skipped_no_partner);
  s.add(join(k, "skipped_degenerate"), r.skipped_degenerate);
  s.add(join(k, "segments"), r.segments.size());
  for (std::size_t n = 0; n < r.segments.size(); ++n) {
    const std::string sk = join(k, "segment." + std::to_string(n));
    s.add(join(sk, "t_begin_s"), r.segments[n].t_begin);
    s.add(join(sk, "t_end_s"), r.segments[n].t_end);
    s.add(join(sk, "pairs"), r.segments[n].pairs);
    s.add(join(sk, "mean"), r.segments[n].mean);
  }
  s.add(join(k, "segments_used"), r.summary.count);
  s.add(join(k, "mean"), r.summary.mean);
  s.add(join(k, "std_sample"), r.summary.std_sample);
  s.add(join(k, "std_population"), r.summary.std_population);
}

void add_bubbles(Summary& s, const BubbleSequenceResult& r, const BubbleOptions& o,
                 std::string_view prefix) {
  const std::string k(prefix);
  s.add(join(k, "threshold"), o.threshold);
  s.add(join(k, "connectivity"), o.connectivity == Connectivity::four ? "4" : "8");
  s.add(join(k, "min_cells"), o.min_cells);
  s.add(join(k, "reject_touching_roi"), o.reject_touching_roi ? "true" : "false");
  if (o.row_tolerance > 0.0)
    s.add(join(k, "row_tolerance_m"), o.row_tolerance);
  else
    s.add(join(k, "row_tolerance_m"), "auto");  // half the mean diameter, frame by frame
  add_roi(s, k, o.roi);
  s.add(join(k, "frames"), r.frames);
  s.add(join(k, "rejected_touching"), r.rejected_touching);
  s.add(join(k, "rejected_small"), r.rejected_small);
  s.add(join(k, "diameter"), r.diameter, "_m");
  s.add(join(k, "spacing"), r.spacing, "_m");
  s.add(join(k, "per_frame"), r.bubbles_per_frame);
  s.add(join(k, "per_row"), r.bubbles_per_row);
}

}  // namespace vb::analysis
