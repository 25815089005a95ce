#pragma once
// `vibrobed diff`: compares two HDF5 files dataset by dataset, with relative/absolute
// tolerances that a YAML file can set per dataset (glob patterns), and reports where and how
// badly they disagree. Regression tests and verification cases use it to compare runs.
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace vb::io {

struct DiffOptions {
  double rtol = 0, atol = 0;    // defaults for datasets the tolerances file does not cover
  std::string tolerances_file;  // optional YAML, see load_tolerances
};

// Values a and b agree when |a-b| <= max(rtol*max(|a|,|b|), atol). NaN never agrees.
struct Tolerance {
  double rtol = 0, atol = 0;
};

struct ToleranceRule {
  std::string pattern;  // dataset path, '*' matches any run of characters (including '/')
  Tolerance tol;        // already completed from the defaults
};

struct ToleranceTable {
  Tolerance defaults;
  std::vector<ToleranceRule> rules;  // in file order

  // The most specific rule matching `dataset`: the longest pattern, then the one with fewer
  // '*', then the earlier one. nullptr when none matches.
  const ToleranceRule* match(const std::string& dataset) const;
  Tolerance for_dataset(const std::string& dataset) const;
};

// Reads a tolerances file:
//   default: {rtol: 1.0e-9, atol: 0.0}
//   datasets:
//     "/probe_points/pressure": {rtol: 1.0e-6, atol: 1.0e-3}
//     "/fields/*": {atol: 1.0e-12}
// Values missing in `default` come from `cli`; values missing in a dataset entry come from
// the (completed) default. Throws vb::ConfigError "<file>:<line>:<col>: <key>: <problem>".
ToleranceTable load_tolerances(const std::string& path, Tolerance cli);

bool glob_match(std::string_view pattern, std::string_view text);
bool within_tolerance(double a, double b, Tolerance tol);

// Compares every dataset of files `a` and `b` and writes a report. Returns 0 when they agree,
// 1 when they differ, 2 when a file cannot be read or the tolerances file is invalid.
int diff_files(const std::string& a, const std::string& b, const DiffOptions& options,
               std::ostream& report);

}  // namespace vb::io
