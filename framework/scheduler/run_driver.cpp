#include "framework/scheduler/run_driver.hpp"

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <unistd.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "framework/config/pipeline_file.hpp"
#include "framework/io/checkpoint_io.hpp"
#include "framework/io/diff.hpp"
#include "framework/io/h5.hpp"
#include "framework/parallel/ranks.hpp"
#include "framework/scheduler/output_files.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace fs = std::filesystem;
namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

// Progress and summary lines go both to the terminal (a) and to <results>/run.log (b). The log
// is best effort: when it cannot be written (a full disk) the terminal must still get every line,
// above all the one that says why the run stopped.
class TeeBuf : public std::streambuf {
 public:
  TeeBuf(std::streambuf* a, std::streambuf* b) : a_(a), b_(b) {}

 protected:
  int overflow(int c) override {
    if (c == EOF) return !EOF;
    b_->sputc(char(c));
    return a_->sputc(char(c));
  }
  int sync() override {
    b_->pubsync();
    return a_->pubsync();
  }

 private:
  std::streambuf *a_, *b_;
};

// Two runs writing into one results directory would corrupt each other's files, and HDF5's own
// locks are off so that readers can open what a run writes (framework/io/h5.cpp). A run holds
// an exclusive flock on its run.log from start to end instead; another run (a second --resume,
// an --overwrite) refuses the directory while it is held. Readers never take it.
class RunDirLock {
 public:
  explicit RunDirLock(const fs::path& log) {
    fd_ = ::open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      busy_ = errno == EWOULDBLOCK;
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RunDirLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;
  bool busy() const { return busy_; }

 private:
  int fd_ = -1;
  bool busy_ = false;
};

void refuse_if_in_use(const fs::path& dir) {
  const fs::path log = dir / "run.log";
  if (fs::exists(log) && RunDirLock(log).busy())
    throw ConfigError("results directory '" + dir.string() + "' is being written by another vibrobed run (its run.log is locked); wait for it to end or choose another with -o DIR");
}

}  // namespace

std::vector<std::string> list_checkpoints(const std::string& results_dir) {
  std::vector<std::string> out;
  const fs::path dir = fs::path(results_dir) / "checkpoints";
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && e.path().extension() == ".h5") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());  // zero-padded tick numbers sort in time order
  return out;
}

namespace {

std::string checkpoint_name(std::int64_t tick) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "checkpoint_%015lld.h5", static_cast<long long>(tick));
  return buf;
}

// Checkpoint period in ticks: run.checkpoint.every rounded up to whole macro steps, so every
// checkpoint falls where all solvers are at the same time. every = 0 picks end_time / 20;
// every_steps > 0 counts macro steps instead.
std::int64_t checkpoint_ticks(const Simulation& sim) {
  const auto& c = sim.run_settings()["checkpoint"];
  const std::int64_t macro = sim.schedule().macro_ticks;
  if (const std::int64_t steps = c.value("every_steps", std::int64_t(0)); steps > 0) return steps * macro;
  double every = c.value("every", 0.0);
  if (every < 0) return 0;
  if (every == 0) every = sim.end_time() / 20.0;
  const auto ticks = std::int64_t(std::ceil(every / sim.schedule().base_dt - 1e-9));
  return std::max<std::int64_t>(macro, (ticks + macro - 1) / macro * macro);
}

// The failure snapshot's period in ticks: run.failure_snapshot_every macro steps.
std::int64_t snapshot_ticks(const Simulation& sim) {
  const int every = sim.run_settings().value("failure_snapshot_every", 100);
  return every > 0 ? std::int64_t(every) * sim.schedule().macro_ticks : 0;
}

std::string failure_checkpoint_name(std::int64_t tick) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "before_failure_%015lld.h5", static_cast<long long>(tick));
  return buf;
}

}  // namespace

int run_pipeline(const std::string& file_arg, const std::vector<std::string>& overrides, const RunOptions& opts) {
  // Over ranks (framework/parallel/ranks.hpp) every rank goes through all of this and builds the
  // whole pipeline. The root alone touches the results directory: the checks on it are the root's
  // and their verdict every rank's (on_root), the other ranks set their components up without an
  // OutputFiles (components write nothing without one) and save state without writing it.
  const bool root = parallel::is_root();
  const bool over_ranks = parallel::active();

  // Where a restart comes from, and therefore which pipeline and results directory it uses.
  // Every rank reads this for itself: nothing is written before the first on_root below.
  std::string checkpoint = opts.restart_file;
  std::string file = file_arg;
  if (!opts.resume_dir.empty()) {
    const auto all = list_checkpoints(opts.resume_dir);
    if (all.empty()) throw ConfigError("--resume " + opts.resume_dir + ": no checkpoints in " + opts.resume_dir + "/checkpoints");
    checkpoint = all.back();
    if (file.empty()) file = (fs::path(opts.resume_dir) / "pipeline.yaml").string();
  }
  if (file.empty()) throw ConfigError("no pipeline file given");
  const bool restarting = !checkpoint.empty();
  if (restarting && !fs::exists(checkpoint)) throw ConfigError("--restart: checkpoint '" + checkpoint + "' not found");

  // 1. Validate and build everything once without an output directory: a pipeline that fails
  //    here leaves no trace on disk.
  parallel::all_or_none([&] {
    Simulation dry(resolve_pipeline(file, overrides));
    dry.setup(nullptr);
  });
  Simulation sim(resolve_pipeline(file, overrides));
  fs::path dir = opts.output_dir.empty() ? fs::path(sim.run_settings()["output_dir"].get<std::string>())
                                         : fs::path(opts.output_dir);
  if (restarting && opts.output_dir.empty()) dir = fs::path(checkpoint).parent_path().parent_path();
  const std::string yaml = to_yaml(sim.pipeline().value);
  io::CheckpointData state;
  std::optional<RunDirLock> dir_lock;  // the root's, held until the run returns
  std::ofstream log;
  auto open_log = [&] {
    dir_lock.emplace(dir / "run.log");
    if (dir_lock->busy()) refuse_if_in_use(dir);
    log.open(dir / "run.log", restarting ? std::ios::app : std::ios::trunc);
  };
  if (restarting) {
    parallel::on_root([&] { refuse_if_in_use(dir); });
    state = io::read_checkpoint(checkpoint);
    sim.restart_at(Simulation::checkpoint_tick(state));
    parallel::on_root([&] {
      fs::create_directories(dir);
      open_log();
    });
  } else {
    parallel::on_root([&] {
      if (fs::exists(dir)) {
        if (!opts.overwrite)
          throw ConfigError("results directory '" + dir.string() +
                            "' already exists; choose another with -o DIR, pass --overwrite to replace it, or "
                            "--resume it");
        refuse_if_in_use(dir);
        fs::remove_all(dir);
      }
      fs::create_directories(dir);
      std::ofstream(dir / "pipeline.yaml") << "# resolved pipeline of " << file << " (extends and --set applied)\n" << yaml;
      open_log();
    });
  }

  // The root's lines go to the terminal and run.log; the other ranks print only the warnings and
  // errors of their components, marked with their rank.
  TeeBuf tee(std::cout.rdbuf(), log.rdbuf());
  std::ostream out(root ? &tee : nullptr);
  // Component warnings (time-step checks, diagnostics) land in the same terminal and log.
  std::shared_ptr<spdlog::logger> logger;
  if (root) {
    logger = std::make_shared<spdlog::logger>("vibrobed", std::make_shared<spdlog::sinks::ostream_sink_mt>(out, true));
    logger->set_pattern("[%l] %v");
  } else {
    logger = std::make_shared<spdlog::logger>("vibrobed", std::make_shared<spdlog::sinks::stdout_sink_mt>());
    logger->set_pattern("[%l] (rank " + std::to_string(parallel::rank()) + ") %v");
    logger->set_level(spdlog::level::warn);
  }
  auto previous_logger = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  struct RestoreLogger {
    std::shared_ptr<spdlog::logger> p;
    ~RestoreLogger() { spdlog::set_default_logger(p); }
  } restore{previous_logger};

  const int threads = sim.run_settings().value("threads", 0);
  if (threads > 0) omp_set_num_threads(threads);
  out << "vibrobed " << VIBROBED_VERSION << ": " << file << " -> " << dir.string() << " (ranks: " << parallel::size()
      << ", threads per rank: " << omp_get_max_threads() << ")\n";
  if (restarting) out << "restarting from " << checkpoint << " at t = " << sim.time() << " s\n";
  out << sim.schedule().describe() << std::flush;

  // The terminal gets one line per error; run.log also gets HDF5's whole error stack behind it.
  auto log_hdf5_stack = [&log](const std::string& what) {
    const std::string stack = io::hdf5_error_stack_for(what);
    if (!stack.empty()) log << "HDF5 error stack of the error above:\n" << stack << std::flush;
  };
  // Errors outside the stepping loop (set-up with outputs, the final checkpoint, closing files)
  // reach the command line's handler, which prints them; run.log records them on the way.
  auto log_escaping = [&](const std::exception& e) {
    log << "error: " << e.what() << "\n";
    log_hdf5_stack(e.what());
  };

  OutputFiles outputs(dir, yaml);
  try {
    // The set-up gathers every component's ConfigError before it throws, so every rank gets here.
    parallel::all_or_none([&] {
      sim.setup(root ? &outputs : nullptr);
      if (restarting) sim.load_state(state);
    });
  } catch (const std::exception& e) {
    log_escaping(e);
    throw;
  }

  const fs::path ckpt_dir = dir / "checkpoints";
  if (root) fs::create_directories(ckpt_dir);
  const int keep = sim.run_settings()["checkpoint"].value("keep", 3);
  auto write_checkpoint = [&] {
    const io::CheckpointData now = sim.save_state();  // on every rank: a component may gather its state
    if (!root) return;
    io::write_checkpoint((ckpt_dir / checkpoint_name(sim.tick())).string(), now);
    auto all = list_checkpoints(dir.string());
    for (std::size_t i = 0; i + std::size_t(keep) < all.size(); ++i) fs::remove(all[i]);
  };

  g_signal = 0;
  auto old_int = std::signal(SIGINT, on_signal);
  auto old_term = std::signal(SIGTERM, on_signal);
  RunHooks hooks;
  // Over ranks the ranks stop at the same tick, whichever of them got the signal.
  // The poll is a collective there: at macro-step ends at least 16 ticks apart, so that it costs
  // small scenes nothing (every rank polls at the same ticks).
  if (over_ranks)
    hooks.stop_requested = [last = std::int64_t(0)](std::int64_t tick) mutable {
      if (tick - last < 16) return false;
      last = tick;
      return parallel::max_over_ranks(g_signal.load()) != 0;
    };
  else hooks.stop_requested = [](std::int64_t) { return g_signal.load() != 0; };
  hooks.checkpoint_ticks = checkpoint_ticks(sim);
  hooks.checkpoint = write_checkpoint;
  // The last good state, kept in memory (a copy of what a checkpoint holds), so that a run that
  // fails leaves the state just before the failure on disk for debugging and restart. Over ranks
  // the snapshot is collective (every rank gathers the DEM's state), and the root writes it when
  // every rank meets the failure alike (RunErrorOnEveryRank); a failure of one rank alone aborts
  // every rank before one could be written.
  io::CheckpointData last_good;
  std::int64_t last_good_tick = -1;
  hooks.snapshot_ticks = snapshot_ticks(sim);
  hooks.snapshot = [&] {
    last_good = sim.save_state();
    last_good_tick = sim.tick();
  };
  int code = 0;
  try {
    sim.run(root ? &out : nullptr, hooks);
  } catch (const RunError& e) {
    // Over ranks a failure that every rank met alike (RunErrorOnEveryRank: the DEM agrees on
    // its failures collectively) stops as on one rank, the root writing the failure checkpoint;
    // any other may be one rank's alone and stops them all at once.
    if (over_ranks && !dynamic_cast<const RunErrorOnEveryRank*>(&e)) {
      std::ostringstream line;
      line << "run stopped (rank " << parallel::rank() << ") at t = " << sim.time() << " s: " << e.what();
      log << line.str() << "\n";  // the root's run.log; the terminal gets it from abort_all
      log_hdf5_stack(e.what());
      log.flush();
      parallel::abort_all(line.str(), 2);
    }
    out << "run stopped at t = " << sim.time() << " s: " << e.what() << "\n";
    log_hdf5_stack(e.what());
    code = 2;
    if (last_good_tick >= 0) {
      const fs::path path = ckpt_dir / failure_checkpoint_name(last_good_tick);
      try {
        if (root) io::write_checkpoint(path.string(), last_good);
        out << "the last good state (t = " << double(last_good_tick) * sim.schedule().base_dt << " s, tick "
            << last_good_tick << ") is in " << path.string() << "; rerun from it with: vibrobed run "
            << (dir / "pipeline.yaml").string() << " --restart " << path.string()
            << " (add --set KEY=VALUE to change what the message above points at)\n";
      } catch (const std::exception& w) {
        out << "could not write the failure checkpoint " << path.string() << ": " << w.what() << "\n";
        log_hdf5_stack(w.what());
      }
    } else {
      out << "no failure checkpoint: run.failure_snapshot_every is 0\n";
    }
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  const int stop_signal = parallel::max_over_ranks(g_signal.load());
  // Whether the final state still needs its checkpoint: the root sees the directory.
  auto final_state_unsaved = [&] {
    const auto all = list_checkpoints(dir.string());
    return all.empty() || all.back() != (ckpt_dir / checkpoint_name(sim.tick())).string();
  };
  try {
    if (stop_signal) {
      write_checkpoint();
      out << "stopped by signal " << stop_signal << " at t = " << sim.time()
          << " s; outputs so far and a checkpoint are in " << dir.string()
          << " (continue with: vibrobed run --resume " << dir.string() << ")\n";
      code = 128 + stop_signal;
    } else if (code == 0 && parallel::broadcast_from_root(root && final_state_unsaved())) {
      write_checkpoint();  // the final state, so a finished run can be extended with --resume
    }
    sim.finish();
  } catch (const std::exception& e) {
    log_escaping(e);
    throw;
  }
  const std::string timing = sim.timing_table();  // over ranks, a reduction on every rank
  out << timing << std::flush;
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
