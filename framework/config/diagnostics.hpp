#pragma once
// Collects every error of a validation pass, so users fix all of them in one go.
#include <string>
#include <vector>

#include "framework/config/source_map.hpp"
#include "framework/core/errors.hpp"

namespace vb {

class Diagnostics {
 public:
  // "file:line:col: key.path: message"
  void error(const SourceMap& marks, const std::string& path, const std::string& message) {
    errors_.push_back(marks.find(path).str() + ": " + (path.empty() ? "<top level>" : path) + ": " +
                      message);
  }
  void error_text(std::string text) { errors_.push_back(std::move(text)); }
  bool empty() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  void throw_if_any(const std::string& what) const {
    if (errors_.empty()) return;
    std::string msg = std::to_string(errors_.size()) + (errors_.size() == 1 ? " error" : " errors") +
                      " in " + what + ":";
    for (const auto& e : errors_) msg += "\n  " + e;
    throw ConfigError(msg);
  }

 private:
  std::vector<std::string> errors_;
};

// Names in `valid` close to `name` (edit distance), best first, for "did you mean ...".
std::vector<std::string> close_matches(const std::string& name, const std::vector<std::string>& valid);
std::string did_you_mean(const std::string& name, const std::vector<std::string>& valid);

}  // namespace vb
