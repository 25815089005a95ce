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
  std::string output_dir;    // empty: the pipeline's run.output_dir
  bool overwrite = false;
  std::string restart_file;  // continue from this checkpoint, appending to its run's outputs
  std::string resume_dir;    // continue from the latest checkpoint of this results directory
};

// Checkpoint files of a results directory, oldest first.
std::vector<std::string> list_checkpoints(const std::string& results_dir);

// Validates and builds the whole pipeline first (a run that fails validation writes nothing),
// then creates the results directory, runs, and prints the timing table. Exit code. Under a
// launcher every rank calls it: one run over the ranks, whose files the root alone writes
// (framework/parallel/ranks.hpp).
int run_pipeline(const std::string& file, const std::vector<std::string>& overrides, const RunOptions& opts);

struct DiffArgs {
  std::string a, b;
  double rtol = 0.0, atol = 0.0;
  std::string tolerances;
};
void add_diff_args(CLI::App* cmd, DiffArgs& args);
int run_diff(const DiffArgs& args);

}  // namespace vb
