#pragma once
// `vibrobed sweep FILE`: runs every run of a sweep file as its own `vibrobed run` process
// (serially, or -j N at a time, or as job scripts for a cluster scheduler), analyses each run
// with the registered analysis (framework/analysis/analysis_provider.hpp), and gathers the
// results into a table (summary.txt, sweep.csv, sweep.h5) and the analysis's figures.
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/sweep/sweep_file.hpp"
#include "framework/sweep/sweep_table.hpp"
#include "framework/sweep/svg_plot.hpp"

namespace vb::sweep {

struct SweepOptions {
  std::string file;
  std::vector<std::string> sets;  // added to every run after the file's shared ones
  std::string output_dir;         // replaces the file's output_dir
  int jobs = 1;                   // processes at a time
  bool overwrite = false;         // replace existing run results
  bool check = false;             // resolve and validate every run; run nothing
  bool gather_only = false;       // analyse and tabulate existing results; run nothing
  std::string emit_jobs;          // write one job script per run into this directory; run nothing
  // Under mpirun: rank r runs the runs r, r + N, r + 2N, ... of the plan (each still its own
  // `vibrobed run` process, -j at a time per rank), so one sweep spans the nodes of an
  // allocation; rank 0 then analyses and tabulates all of them (the file system is shared).
  bool mpi = false;
  // --emit-jobs: each job one run over this many ranks (issue 13; the launcher starts them) and
  // this many OpenMP threads per rank (0: leave OMP_NUM_THREADS to the scheduler).
  int job_ranks = 1;
  int job_threads = 0;
  std::string job_launcher = "srun";
  // Keys replacing those of the file's `analysis:` (for short runs; the analysis's command-line
  // options fill them).
  nlohmann::json analysis_overrides = nlohmann::json::object();
};

// Exit code: 0 every run ran and was analysed; 1 some run failed or has no analysis (the table
// is still written, with the run's status); 2 bad input or results that would be overwritten.
int run_sweep(const SweepOptions& options, std::ostream& out);

// The shell script of one run for a cluster scheduler (plain bash; #SBATCH lines for Slurm).
std::string job_script(const SweepRun& run, const std::string& binary, const std::string& working_dir,
                       const std::string& sweep_file, bool overwrite,
                       int ranks = 1, int threads = 0, const std::string& launcher = "srun");

}  // namespace vb::sweep
