#include "framework/parallel/ranks.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "framework/config/config_view.hpp"
#include "framework/core/errors.hpp"

namespace vb::parallel {

namespace {
bool owner = false;

// What a launcher sets to tell a process how many ranks its run has (Slurm's only together
// with SLURM_PROCID: SLURM_NTASKS alone is also set in a batch script outside any srun).
constexpr const char* kSizeVariables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"};

int launched_size() {
  for (const char* v : kSizeVariables)
    if (const char* s = std::getenv(v)) return std::atoi(s);
  if (std::getenv("SLURM_PROCID"))
    if (const char* s = std::getenv("SLURM_NTASKS")) return std::atoi(s);
  return 1;
}

void broadcast(std::string& s, int from) {
  int n = int(s.size());
  MPI_Bcast(&n, 1, MPI_INT, from, comm());
  s.resize(std::size_t(n));
  if (n > 0) MPI_Bcast(s.data(), n, MPI_CHAR, from, comm());
}
}  // namespace

void init_if_launched(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised || launched_size() <= 1) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  owner = true;
}

void finalize() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (owner && !finalised) MPI_Finalize();
  owner = false;
}

bool active() { return size() > 1; }

namespace {
bool mpi_running() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised && !finalised;
}
}  // namespace

int rank() {
  int r = 0;
  if (mpi_running()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  int n = 1;
  if (mpi_running()) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

MPI_Comm comm() { return MPI_COMM_WORLD; }

void abort_all(const std::string& message, int code) {
  std::fflush(stdout);  // this rank's lines so far come before its last
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
  if (active()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

void all_or_none(const std::function<void()>& step) {
  if (!active()) return step();
  std::string message;
  bool failed = false;
  try {
    step();
  } catch (const ConfigError& e) {
    message = e.what();
    failed = true;
  }
  int first = failed ? rank() : size();
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm());
  if (first == size()) return;
  broadcast(message, first);
  throw ConfigError(message);
}

void on_root(const std::function<void()>& act) {
  if (!active()) return act();
  MPI_Barrier(comm());
  all_or_none([&] {
    if (!is_root()) return;
    try {
      act();
    } catch (const ConfigError&) {
      throw;
    } catch (const RunError& e) {
      abort_all("run stopped (rank 0): " + std::string(e.what()), 2);
    } catch (const std::exception& e) {
      abort_all("run stopped (rank 0): internal error: " + std::string(e.what()), 3);
    }
  });
}

bool broadcast_from_root(bool value) {
  if (!active()) return value;
  int v = value ? 1 : 0;
  MPI_Bcast(&v, 1, MPI_INT, 0, comm());
  return v != 0;
}

int max_over_ranks(int value) {
  if (!active()) return value;
  MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_MAX, comm());
  return value;
}

std::vector<Spread> spread_over_ranks(const std::vector<double>& values) {
  std::vector<Spread> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = {values[i], values[i], values[i]};
  if (!active() || values.empty()) return out;
  const int n = int(values.size());
  std::vector<double> lo(values.size()), hi(values.size()), sum(values.size());
  MPI_Reduce(values.data(), lo.data(), n, MPI_DOUBLE, MPI_MIN, 0, comm());
  MPI_Reduce(values.data(), hi.data(), n, MPI_DOUBLE, MPI_MAX, 0, comm());
  MPI_Reduce(values.data(), sum.data(), n, MPI_DOUBLE, MPI_SUM, 0, comm());
  if (is_root())
    for (std::size_t i = 0; i < values.size(); ++i) out[i] = {lo[i], sum[i] / double(size()), hi[i]};
  return out;
}

void leave_launcher_environment() {
  for (const char* v : kSizeVariables) unsetenv(v);
  unsetenv("SLURM_PROCID");
}

void replicate_over_ranks(const ConfigView& component) {
  if (size() <= 1) return;
  static bool said = false;  // one line for all of them
  if (!said && is_root())
    spdlog::info("over {} ranks the DEM splits its box into subdomains and the coupling follows it; the grid's "
                 "components (the gas unless its solver.decomposition splits it, the grid's probes) run whole on every "
                 "rank ({} is the first)",
                 size(), component.string("type"));
  said = true;
}

}  // namespace vb::parallel
