#pragma once
// Results as plain text, one `key: value` line each, in the order added. Keys are dotted
// paths with the unit as a suffix (`cc.lag_s`, `bubbles.diameter.mean_m`); numbers are
// written in the shortest form that reads back to the same double (std::to_chars), NaN as
// `nan`. HDF5 output is the framework's job (framework/io).
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "components/analysis/bubbles.hpp"
#include "components/analysis/correlation.hpp"
#include "components/analysis/stats.hpp"
#include "framework/core/format.hpp"

namespace vb::analysis {

class Summary {
 public:
  // Keys must be non-empty and hold no whitespace or ':'; values no line break.
  // Throws std::invalid_argument otherwise.
  void add(std::string_view key, double value);
  void add(std::string_view key, long long value);
  void add(std::string_view key, std::size_t value) { add(key, static_cast<long long>(value)); }
  void add(std::string_view key, int value) { add(key, static_cast<long long>(value)); }
  void add(std::string_view key, std::string_view value);
  void add(std::string_view key, const char* value) { add(key, std::string_view(value)); }
  // count, mean, std_sample, std_population, min, max under `key.`; `unit` is appended to
  // every key but count (e.g. "_m").
  void add(std::string_view key, const Stats& s, std::string_view unit = "");

  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }
  std::string text() const;
  // Throws std::runtime_error when the file cannot be written.
  void write(const std::filesystem::path& path) const;

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

// The shortest form that reads back to the same double; "nan", "inf" (framework/core/format.hpp).
using vb::format_number;

// The protocol's settings, the segment means and counts, and the result, under `prefix.`:
// <prefix>.mean is the paper's CC and <prefix>.std_sample its error bar.
void add_correlation(Summary& s, const CcResult& r, const CcProtocol& p,
                     std::string_view prefix = "cc");

// The detection settings and the pooled statistics, under `prefix.`; lengths in metres.
void add_bubbles(Summary& s, const BubbleSequenceResult& r, const BubbleOptions& o,
                 std::string_view prefix = "bubbles");

}  // namespace vb::analysis
