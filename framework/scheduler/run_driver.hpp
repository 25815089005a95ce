#pragma once
// `vibrobed run` and `vibrobed diff`: everything between the command line and the Simulation
// (results directory, log file, signals, timing table).
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace vb {

struct RunOptions {
  std::string output_dir;  // empty: the pipeline's run.output_dir
  bool overwrite = false;
};

// Validates and builds the whole pipeline first (a run that fails validation writes nothing),
// then creates the results directory, runs, and prints the timing table. Exit code.
int run_pipeline(const std::string& file, const std::vector<std::string>& overrides, const RunOptions& opts);

struct DiffArgs {
  std::string a, b;
  double rtol = 0.0, atol = 0.0;
  std::string tolerances;
};
void add_diff_args(CLI::App* cmd, DiffArgs& args);
int run_diff(const DiffArgs& args);

}  // namespace vb
