#include "framework/cli/commands.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "framework/analysis/analysis_provider.hpp"
#include "framework/config/diagnostics.hpp"
#include "framework/config/pipeline_file.hpp"
#include "framework/config/schema_doc.hpp"
#include "framework/config/schema_validation.hpp"
#include "framework/core/component.hpp"
#include "framework/core/errors.hpp"
#include "framework/parallel/ranks.hpp"
#include "framework/scheduler/run_driver.hpp"
#include "framework/scheduler/simulation.hpp"
#include "framework/sweep/sweep.hpp"

namespace vb::cli {
namespace {

struct PipelineArgs {
  std::string file;
  std::vector<std::string> sets;
};

void add_pipeline_args(CLI::App* cmd, PipelineArgs& a) {
  cmd->add_option("file", a.file, "pipeline YAML file")->required();
  cmd->add_option("--set", a.sets, "override a key: --set path.to.key=value (repeatable)");
}

int check(const PipelineArgs& a) {
  set_check_mode(true);
  Simulation sim(resolve_pipeline(a.file, a.sets));
  sim.setup(nullptr);
  std::cout << a.file << ": OK (" << sim.schedule().components.size() << " components, "
            << sim.end_tick() << " base steps of " << sim.schedule().base_dt << " s to t = " << sim.end_time()
            << " s)\n";
  return 0;
}

int graph(const PipelineArgs& a, bool dot) {
  // The graph is the pipeline's, whatever the packings: like `vibrobed check`, build packings
  // still to be poured from their stand-ins. The warning that says so goes to stderr, so that
  // `vibrobed graph --dot FILE | dot -Tsvg` gets DOT only.
  set_check_mode(true);
  auto previous = spdlog::default_logger();
  auto to_stderr = std::make_shared<spdlog::logger>("vibrobed", std::make_shared<spdlog::sinks::stderr_sink_mt>());
  to_stderr->set_pattern("[%l] %v");
  spdlog::set_default_logger(to_stderr);
  struct Restore {
    std::shared_ptr<spdlog::logger> p;
    ~Restore() { spdlog::set_default_logger(p); }
  } restore{previous};
  Simulation sim(resolve_pipeline(a.file, a.sets));
  std::cout << (dot ? sim.schedule().dot() : sim.schedule().describe());
  return 0;
}

int components(const std::string& type) {
  const auto& registry = ComponentRegistry::instance();
  if (type.empty()) {
    for (const auto& t : registry.types()) std::printf("%-28s %s\n", t.c_str(), registry.find(t)->summary.c_str());
    std::printf("\nvibrobed components TYPE lists a type's keys.\n");
    return 0;
  }
  const auto* info = registry.find(type);
  if (!info) throw ConfigError("unknown component type '" + type + "'; " + did_you_mean(type, registry.types()));
  std::printf("%s: %s\n(schema: schemas/%s)\n  type: \"%s\", required\n%s", type.c_str(), info->summary.c_str(),
              info->schema.c_str(), type.c_str(), document_schema(load_schema(info->schema)).c_str());
  return 0;
}

// Over ranks, an error other than a ConfigError may be this rank's alone: it stops them all, so
// that none waits for it in a collective.
void stop_every_rank_if_many(const std::string& what, int code) {
  if (parallel::active())
    parallel::abort_all("run stopped (rank " + std::to_string(parallel::rank()) + "): " + what, code);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vibrobed: CFD-DEM of vibrated gas-fluidized beds"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(VIBROBED_VERSION));

  PipelineArgs run_args, check_args, graph_args;
  RunOptions run_opts;
  auto* run_cmd = app.add_subcommand("run", "run a pipeline");
  run_cmd->add_option("file", run_args.file, "pipeline YAML file (with --resume: defaults to RUN_DIR/pipeline.yaml)");
  run_cmd->add_option("--set", run_args.sets, "override a key: --set path.to.key=value (repeatable)");
  run_cmd->add_option("--restart", run_opts.restart_file, "continue from this checkpoint, appending to its run's outputs");
  run_cmd->add_option("--resume", run_opts.resume_dir, "continue the run in RUN_DIR from its latest checkpoint");
  run_cmd->add_option("-o,--output", run_opts.output_dir, "results directory (default: run.output_dir)");
  run_cmd->add_flag("--overwrite", run_opts.overwrite, "replace an existing results directory");

  auto* check_cmd = app.add_subcommand("check", "validate a pipeline and build every component without stepping");
  add_pipeline_args(check_cmd, check_args);

  bool dot = false;
  auto* graph_cmd = app.add_subcommand("graph", "print the order of execution within one macro step");
  add_pipeline_args(graph_cmd, graph_args);
  graph_cmd->add_flag("--dot", dot, "print the coupling graph in Graphviz DOT instead");

  std::string comps_type;
  auto* comps_cmd = app.add_subcommand("components", "list the registered component types, or one type's keys");
  comps_cmd->add_option("type", comps_type, "a component type, e.g. gas/vans: print its keys, defaults and units");

  DiffArgs diff_args;
  auto* diff_cmd = app.add_subcommand("diff", "compare two HDF5 result files dataset by dataset");
  add_diff_args(diff_cmd, diff_args);

  // `analyze` and the sweep's analysis options are the registered analysis's.
  const AnalysisProvider* analysis = find_analysis_provider();
  AnalysisProvider::Command analyze_cmd;
  if (analysis) analyze_cmd = analysis->add_analyze_command(app);

  sweep::SweepOptions sw;
  auto* sweep_cmd = app.add_subcommand("sweep", "run a matrix of pipelines (sweep file), analyse each run, tabulate and plot");
  sweep_cmd->add_option("file", sw.file, "sweep YAML file (schemas/sweep.json)")->required();
  sweep_cmd->add_option("-j,--jobs", sw.jobs, "runs at a time, each its own vibrobed run process (default 1)");
  sweep_cmd->add_option("-o,--output", sw.output_dir, "output directory (default: the file's output_dir)");
  sweep_cmd->add_option("--set", sw.sets, "override a key of every run: --set path.to.key=value (repeatable)");
  sweep_cmd->add_flag("--overwrite", sw.overwrite, "replace existing run results");
  sweep_cmd->add_flag("--check", sw.check, "resolve and validate every run; run nothing");
  sweep_cmd->add_flag("--gather-only", sw.gather_only, "analyse and tabulate the results that exist; run nothing");
  sweep_cmd->add_option("--emit-jobs", sw.emit_jobs, "write one job script per run into DIR (cluster); run nothing");
  sweep_cmd->add_option("--ranks", sw.job_ranks, "with --emit-jobs: each job one run over N MPI ranks (default 1)");
  sweep_cmd->add_option("--threads", sw.job_threads, "with --emit-jobs: OpenMP threads per rank (default: the scheduler's)");
  sweep_cmd->add_option("--launcher", sw.job_launcher, "with --emit-jobs --ranks N > 1: what starts the ranks (default srun)");
  sweep_cmd->add_flag("--mpi", sw.mpi, "under mpirun: spread the runs over the ranks (rank r runs r, r+N, ...); rank 0 gathers");
  std::function<void(nlohmann::json&)> sweep_analysis_options;
  if (analysis) sweep_analysis_options = analysis->add_sweep_options(*sweep_cmd);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  // `vibrobed run` under a launcher is one run over its ranks (framework/parallel/ranks.hpp);
  // `sweep --mpi` shares out whole runs instead and sets MPI up itself (framework/sweep/sweep.cpp).
  struct Finalize {
    ~Finalize() { parallel::finalize(); }
  } finalize_at_exit;
  if (*run_cmd) {
    parallel::init_if_launched(&argc, &argv);
    if (!parallel::is_root()) spdlog::set_level(spdlog::level::warn);  // the root alone says how it goes
  }
  try {
    if (*run_cmd && run_args.file.empty() && run_opts.resume_dir.empty()) {
      if (parallel::is_root()) std::cerr << "error: vibrobed run needs a pipeline FILE (or --resume RUN_DIR)\n";
      return 2;
    }
    if (*run_cmd) return run_pipeline(run_args.file, run_args.sets, run_opts);
    if (*check_cmd) return check(check_args);
    if (*graph_cmd) return graph(graph_args, dot);
    if (*comps_cmd) return components(comps_type);
    if (*diff_cmd) return run_diff(diff_args);
    if (*sweep_cmd) {
      if (sweep_analysis_options) sweep_analysis_options(sw.analysis_overrides);
      return sweep::run_sweep(sw, std::cout);
    }
    if (analyze_cmd.command && *analyze_cmd.command) return analyze_cmd.run(std::cout);
  } catch (const ConfigError& e) {
    if (parallel::is_root()) std::cerr << "error: " << e.what() << "\n";  // every rank has it (ranks.hpp)
    return 2;
  } catch (const RunError& e) {
    stop_every_rank_if_many(e.what(), 2);
    std::cerr << "run stopped: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    stop_every_rank_if_many(std::string("internal error: ") + e.what(), 3);
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

}  // namespace vb::cli
