#pragma once
#include <stdexcept>
#include <string>

namespace vb {

// A user-facing error in the pipeline or its inputs. The message already names file:line:col
// and the key path; the CLI prints it and exits non-zero.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run that cannot continue (solver divergence, NaN, particles leaving the domain). The
// message says what, where and when.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vb
