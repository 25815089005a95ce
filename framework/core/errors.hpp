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

// A RunError that every rank of a run over MPI ranks throws at the same point, with the same
// message (the component agreed on it collectively): the run can then stop as a one-rank run
// does, with its failure checkpoint, instead of aborting every rank.
class RunErrorOnEveryRank : public RunError {
 public:
  using RunError::RunError;
};

}  // namespace vb
