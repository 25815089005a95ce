#include "framework/config/diagnostics.hpp"

#include <algorithm>

namespace vb {
namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::vector<std::string> close_matches(const std::string& name, const std::vector<std::string>& valid) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  for (const auto& v : valid) {
    const std::size_t d = edit_distance(name, v);
    const bool prefix = v.size() > 2 && name.size() > 2 &&
                        (v.find(name) != std::string::npos || name.find(v) != std::string::npos);
    if (d <= limit || prefix) scored.emplace_back(d, v);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (auto& [d, v] : scored) out.push_back(v);
  return out;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& valid) {
  std::string msg;
  const auto close = close_matches(name, valid);
  if (!close.empty()) msg += "did you mean '" + close.front() + "'? ";
  msg += "valid names: ";
  for (std::size_t i = 0; i < valid.size(); ++i) msg += (i ? ", " : "") + valid[i];
  return msg;
}

}  // namespace vb
