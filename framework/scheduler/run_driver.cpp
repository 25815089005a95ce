#include "framework/scheduler/run_driver.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "framework/config/pipeline_file.hpp"
#include "framework/io/diff.hpp"
#include "framework/scheduler/output_files.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace fs = std::filesystem;
namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

// Progress and summary lines go both to the terminal and to <results>/run.log.
class TeeBuf : public std::streambuf {
 public:
  TeeBuf(std::streambuf* a, std::streambuf* b) : a_(a), b_(b) {}

 protected:
  int overflow(int c) override {
    if (c == EOF) return !EOF;
    const int r1 = a_->sputc(char(c)), r2 = b_->sputc(char(c));
    return (r1 == EOF || r2 == EOF) ? EOF : c;
  }
  int sync() override { return (a_->pubsync() == 0 && b_->pubsync() == 0) ? 0 : -1; }

 private:
  std::streambuf *a_, *b_;
};

}  // namespace

int run_pipeline(const std::string& file, const std::vector<std::string>& overrides, const RunOptions& opts) {
  // 1. Validate and build everything once without an output directory: a pipeline that fails
  //    here leaves no trace on disk.
  {
    Simulation dry(resolve_pipeline(file, overrides));
    dry.setup(nullptr);
  }
  ResolvedPipeline pipeline = resolve_pipeline(file, overrides);
  Simulation sim(std::move(pipeline));
  const fs::path dir = opts.output_dir.empty() ? fs::path(sim.run_settings()["output_dir"].get<std::string>())
                                               : fs::path(opts.output_dir);
  if (fs::exists(dir)) {
    if (!opts.overwrite)
      throw ConfigError("results directory '" + dir.string() +
                        "' already exists; choose another with -o DIR or pass --overwrite to replace it");
    fs::remove_all(dir);
  }
  fs::create_directories(dir);
  const std::string yaml = to_yaml(sim.pipeline().value);
  std::ofstream(dir / "pipeline.yaml") << "# resolved pipeline of " << file << " (extends and --set applied)\n" << yaml;

  std::ofstream log(dir / "run.log");
  TeeBuf tee(std::cout.rdbuf(), log.rdbuf());
  std::ostream out(&tee);

  auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>((dir / "run.log").string(), false);
  auto console = std::make_shared<spdlog::sinks::stdout_sink_mt>();
  auto logger = std::make_shared<spdlog::logger>("vibrobed", spdlog::sinks_init_list{console, file_sink});
  logger->set_pattern("[%Y-%m-%d %H:%M:%S] [%l] %v");
  logger->flush_on(spdlog::level::info);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);

  const int threads = sim.run_settings().value("threads", 0);
  if (threads > 0) omp_set_num_threads(threads);
  out << "vibrobed " << VIBROBED_VERSION << ": " << file << " -> " << dir.string() << " (" << omp_get_max_threads()
      << " threads)\n"
      << sim.schedule().describe() << std::flush;

  OutputFiles outputs(dir, yaml);
  sim.setup(&outputs);

  g_signal = 0;
  auto old_int = std::signal(SIGINT, on_signal);
  auto old_term = std::signal(SIGTERM, on_signal);
  int code = 0;
  try {
    sim.run(&out, [] { return g_signal.load() != 0; });
  } catch (const RunError& e) {
    out << "run stopped at t = " << sim.time() << " s: " << e.what() << "\n";
    code = 2;
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  if (g_signal) {
    out << "stopped by signal " << g_signal << " at t = " << sim.time() << " s; outputs so far are kept in "
        << dir.string() << "\n";
    code = 128 + g_signal;
  }
  sim.finish();
  out << sim.timing_table() << std::flush;
  spdlog::set_default_logger(previous);
  return code;
}

void add_diff_args(CLI::App* cmd, DiffArgs& a) {
  cmd->add_option("a", a.a, "reference HDF5 file")->required();
  cmd->add_option("b", a.b, "HDF5 file to compare")->required();
  cmd->add_option("--rtol", a.rtol, "relative tolerance: |a-b| <= max(rtol*max(|a|,|b|), atol)");
  cmd->add_option("--atol", a.atol, "absolute tolerance");
  cmd->add_option("--tolerances", a.tolerances, "YAML file of per-dataset tolerances");
}

int run_diff(const DiffArgs& a) {
  io::DiffOptions o;
  o.rtol = a.rtol;
  o.atol = a.atol;
  o.tolerances_file = a.tolerances;
  return io::diff_files(a.a, a.b, o, std::cout);
}

}  // namespace vb
