#include "framework/sweep/sweep.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <limits>
#include <cstdlib>
#include <thread>

#include <mpi.h>

#include "framework/analysis/analysis_provider.hpp"
#include "framework/config/pipeline_file.hpp"
#include "framework/core/component.hpp"
#include "framework/core/errors.hpp"
#include "framework/parallel/ranks.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb::sweep {
namespace fs = std::filesystem;
namespace {

std::string self_binary() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("sweep: cannot find the vibrobed binary (/proc/self/exe): " + ec.message());
  return p.string();
}

std::vector<std::string> run_arguments(const SweepRun& r, const std::string& binary, bool overwrite) {
  std::vector<std::string> a{binary, "run", r.pipeline, "-o", r.results_dir};
  if (overwrite) a.push_back("--overwrite");
  for (const auto& s : r.sets) a.push_back("--set"), a.push_back(s);
  return a;
}

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// Starts `args` with stdout and stderr into `log`, with OMP_NUM_THREADS = `threads` when > 0;
// returns the child's pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log, int threads) {
  const pid_t pid = fork();
  if (pid < 0) throw RunError("sweep: fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    if (threads > 0) setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    // Under mpirun (sweep --mpi) the launcher's variables would make each run think it is one
    // rank of a run over many (framework/parallel/ranks.hpp): every run here is a run of its own.
    parallel::leave_launcher_environment();
    std::vector<char*> argv;
    for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

int check_runs(const SweepPlan& plan, std::ostream& out) {
  set_check_mode(true);  // as `vibrobed check`: packings still to be poured use their stand-ins
  int bad = 0;
  for (const auto& r : plan.runs) {
    try {
      Simulation sim(resolve_pipeline(r.pipeline, r.sets));
      out << r.name << ": OK (" << sim.schedule().components.size() << " components, " << sim.end_tick()
          << " base steps to t = " << sim.end_time() << " s)\n";
    } catch (const ConfigError& e) {
      ++bad;
      out << r.name << ": " << e.what() << "\n";
    }
  }
  out << plan.file << ": " << plan.runs.size() - bad << " of " << plan.runs.size() << " runs resolve and validate\n";
  return bad == 0 ? 0 : 2;
}

int emit_jobs(const SweepPlan& plan, const SweepOptions& o, std::ostream& out) {
  const fs::path dir = o.emit_jobs;
  fs::create_directories(dir);
  const std::string binary = self_binary(), cwd = fs::current_path().string();
  std::string submit = "#!/usr/bin/env bash\n# Submits every run of " + plan.file +
                       " (Slurm; replace sbatch by qsub, or by bash to run them here one by one).\nset -e\n";
  for (const auto& r : plan.runs) {
    const fs::path script = dir / (r.name + ".sh");
    std::ofstream f(script, std::ios::trunc);
    f << job_script(r, binary, cwd, plan.file, o.overwrite, o.job_ranks, o.job_threads, o.job_launcher);
    if (!f) throw RunError("sweep: cannot write " + script.string());
    f.close();
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
    submit += "sbatch " + shell_quote(fs::absolute(script).string()) + "\n";
  }
  const std::string gather = binary + " sweep " + fs::absolute(plan.file).string() +
                             (o.output_dir.empty() ? "" : " -o " + o.output_dir) + " --gather-only";
  const std::string note = "# " + std::to_string(plan.runs.size()) + " job scripts for " + plan.file +
                           ", one run each, results under " + plan.output_dir +
                           "/runs/.\n# Submit them with submit_all.sh (or one by one). When every job is done, gather "
                           "the table and plots from " + cwd + " with:\n#   " + gather + "\n";
  std::ofstream(dir / "submit_all.sh", std::ios::trunc) << submit;
  fs::permissions(dir / "submit_all.sh", fs::perms::owner_exec, fs::perm_options::add);
  std::ofstream(dir / "GATHER.txt", std::ios::trunc) << note;
  out << note << "wrote " << plan.runs.size() << " scripts, submit_all.sh and GATHER.txt into " << dir.string() << "\n";
  return 0;
}

// Runs every run as its own process, at most `jobs` at a time; exit code per run.
std::map<std::string, int> execute(const SweepPlan& plan, const SweepOptions& o, std::ostream& out) {
  const std::string binary = self_binary();
  const fs::path logs = fs::path(plan.output_dir) / "logs";
  fs::create_directories(logs);
  std::map<std::string, int> codes;
  std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  std::size_t next = 0;
  const int jobs = std::max(1, o.jobs);
  // Runs side by side share the cores: without this each would start one OpenMP thread per core
  // and the oversubscribed, spin-waiting teams run the DEM many times slower. A user's own
  // OMP_NUM_THREADS is left alone.
  const int threads = std::getenv("OMP_NUM_THREADS") || jobs == 1
                          ? 0
                          : std::max(1, int(std::thread::hardware_concurrency()) / jobs);
  auto wait_one = [&] {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw RunError("sweep: waitpid failed");
    auto it = running.find(pid);
    if (it == running.end()) return;
    const SweepRun& r = plan.runs[it->second.first];
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    codes[r.name] = exit_code(status);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f", s);
    out << "[sweep] finished " << r.name << ": exit " << codes[r.name] << " (" << buf << " s; log "
        << (logs / (r.name + ".log")).string() << ")\n" << std::flush;
    running.erase(it);
  };
  while (next < plan.runs.size() || !running.empty()) {
    if (next < plan.runs.size() && int(running.size()) < jobs) {
      const SweepRun& r = plan.runs[next];
      const pid_t pid = spawn(run_arguments(r, binary, o.overwrite), (logs / (r.name + ".log")).string(), threads);
      out << "[sweep] started " << r.name << " (" << next + 1 << "/" << plan.runs.size() << ")";
      if (threads > 0) out << " with OMP_NUM_THREADS=" << threads;
      out << "\n" << std::flush;
      running.emplace(pid, std::make_pair(next, std::chrono::steady_clock::now()));
      ++next;
    } else {
      wait_one();
    }
  }
  return codes;
}

// MPI for `sweep --mpi`: initialised only in that mode, so a plain vibrobed never touches MPI.
// `vibrobed run` over ranks initialises MPI through framework/parallel instead; the two never
// meet in one process (the command line does that for `run` only), and each finalises only what
// it initialised.
class MpiWorld {
 public:
  MpiWorld() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) MPI_Init(nullptr, nullptr), owner_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiWorld() {
    if (owner_) MPI_Finalize();
  }
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
  bool owner_ = false;
};

// This rank's share of the runs: every size-th, starting at its rank (deterministic, so every
// rank knows who runs what without talking).
SweepPlan share_of(const SweepPlan& plan, int rank, int size) {
  SweepPlan mine = plan;
  mine.runs.clear();
  for (std::size_t i = std::size_t(rank); i < plan.runs.size(); i += std::size_t(size)) mine.runs.push_back(plan.runs[i]);
  return mine;
}

}  // namespace

std::string job_script(const SweepRun& r, const std::string& binary, const std::string& working_dir,
                       const std::string& sweep_file, bool overwrite, int ranks, int threads,
                       const std::string& launcher) {
  if (ranks < 1) throw ConfigError("sweep: --ranks must be at least 1");
  if (threads < 0) throw ConfigError("sweep: --threads must be at least 0");
  std::string s = "#!/usr/bin/env bash\n";
  s += "# vibrobed sweep job: run " + r.name + " (method " + r.method + ") of " + sweep_file + ".\n";
  s += "# Submit with sbatch (Slurm) or qsub, or run with bash. Afterwards gather the sweep with\n";
  s += "#   vibrobed sweep " + sweep_file + " --gather-only\n";
  s += "#SBATCH --job-name=" + r.name + "\n";
  if (ranks == 1) s += "#SBATCH --nodes=1\n";
  s += "#SBATCH --ntasks=" + std::to_string(ranks) + "\n";
  if (threads > 0) s += "#SBATCH --cpus-per-task=" + std::to_string(threads) + "\n";
  s += "set -euo pipefail\ncd " + shell_quote(working_dir) + "\n";
  if (threads > 0) s += "export OMP_NUM_THREADS=" + std::to_string(threads) + "\n";
  // One run over the job's ranks (issue 13): the launcher starts them, vibrobed splits the run.
  const std::string launch = ranks > 1 ? " " + launcher + " -n " + std::to_string(ranks) : std::string();
  // A job that died (time limit, node failure) or was requeued continues from its last
  // checkpoint when it is submitted again; a run finished already is resumed from its end and
  // returns at once. Only a first start writes a fresh results directory.
  s += "out=" + shell_quote(r.results_dir) + "\n";
  s += "if compgen -G \"$out/checkpoints/checkpoint_*.h5\" >/dev/null; then\n  exec" + launch + " " + shell_quote(binary) +
       " run --resume \"$out\"\nfi\nexec" + launch;
  for (const auto& a : run_arguments(r, binary, overwrite)) s += " " + shell_quote(a);
  return s + "\n";
}

int run_sweep(const SweepOptions& o, std::ostream& out) {
  SweepPlan plan = load_sweep(o.file, o.sets, o.output_dir);
  for (const auto& [key, value] : o.analysis_overrides.items()) plan.analysis[key] = value;
  if (o.jobs < 1) throw ConfigError("sweep: -j must be at least 1");

  if (o.check) return check_runs(plan, out);
  if (!o.emit_jobs.empty()) return emit_jobs(plan, o, out);
  const AnalysisProvider& analysis = analysis_provider();

  std::optional<MpiWorld> mpi;
  if (o.mpi) mpi.emplace();
  std::map<std::string, int> codes;
  if (!o.gather_only) {
    // Every rank sees the same directories here (nothing has started yet), so they all refuse
    // together or none does; the barrier keeps a fast rank from creating one before a slow
    // rank has looked.
    std::vector<std::string> existing;
    for (const auto& r : plan.runs)
      if (fs::exists(r.results_dir)) existing.push_back(r.results_dir);
    if (mpi) MPI_Barrier(MPI_COMM_WORLD);
    if (!existing.empty() && !o.overwrite) {
      std::string msg = "sweep: " + std::to_string(existing.size()) +
                        " results directories exist already (use --overwrite to replace them, or --gather-only to "
                        "tabulate them):";
      for (const auto& e : existing) msg += "\n  " + e;
      throw ConfigError(msg);
    }
    if (!mpi) {
      codes = execute(plan, o, out);
    } else {
      // Each rank runs its share; rank 0 collects every run's exit code (INT_MIN = not mine).
      std::vector<int> mine(plan.runs.size(), std::numeric_limits<int>::min()), all(plan.runs.size());
      const SweepPlan share = share_of(plan, mpi->rank(), mpi->size());
      out << "[sweep] rank " << mpi->rank() << " of " << mpi->size() << ": " << share.runs.size() << " of "
          << plan.runs.size() << " runs\n" << std::flush;
      std::map<std::string, int> local;
      try {
        local = execute(share, o, out);
      } catch (const std::exception& e) {
        out << "[sweep] rank " << mpi->rank() << ": " << e.what() << "\n";  // its runs count as failed
      }
      for (std::size_t i = 0; i < plan.runs.size(); ++i)
        if (int(i % std::size_t(mpi->size())) == mpi->rank()) {
          auto it = local.find(plan.runs[i].name);
          mine[i] = it == local.end() ? 3 : it->second;
        }
      MPI_Reduce(mine.data(), all.data(), int(mine.size()), MPI_INT, MPI_MAX, 0, MPI_COMM_WORLD);
      if (mpi->rank() != 0) return 0;
      for (std::size_t i = 0; i < plan.runs.size(); ++i) codes[plan.runs[i].name] = all[i];
    }
  } else if (mpi && mpi->rank() != 0) {
    return 0;
  }

  // Analyse each run that has results, with the sweep's options.
  std::map<std::string, std::string> failed;
  const fs::path logs = fs::path(plan.output_dir) / "logs";
  fs::create_directories(logs);
  for (const auto& r : plan.runs) {
    if (auto it = codes.find(r.name); it != codes.end() && it->second != 0) {
      failed[r.name] = "run failed (exit " + std::to_string(it->second) + ")";
      continue;
    }
    if (!fs::exists(r.results_dir)) continue;
    std::ofstream log(logs / (r.name + ".analyze.log"), std::ios::trunc);
    int rc = 2;
    try {
      rc = analysis.analyze(r.results_dir, plan.analysis, log);
    } catch (const std::exception& e) {
      log << "error: " << e.what() << "\n";
    }
    if (rc != 0) failed[r.name] = "analysis failed (see logs/" + r.name + ".analyze.log)";
  }

  const TableLayout layout = analysis.table_layout();
  std::vector<SweepRow> rows = gather_rows(plan.runs, analysis);
  bool all_ok = true;
  for (auto& row : rows) {
    if (auto it = failed.find(row.name); it != failed.end()) {
      row.status = it->second;
      blank_values(row, layout);
    }
    all_ok = all_ok && row.status == "ok";
  }
  const fs::path dir = plan.output_dir;
  const std::string text = table_text(rows, layout, plan.file);
  std::ofstream(dir / "summary.txt", std::ios::trunc) << text;
  std::ofstream(dir / "sweep.csv", std::ios::trunc) << table_csv(rows, layout);
  write_table_h5(dir / "sweep.h5", rows, layout, plan.file);
  std::string written = (dir / "summary.txt").string() + ", sweep.csv, sweep.h5";
  for (const auto& figure : analysis.write_figures(dir, rows)) written += ", " + figure;
  out << text << "wrote " << written << "\n";
  return all_ok ? 0 : 1;
}

}  // namespace vb::sweep
