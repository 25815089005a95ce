#pragma once
// The ranks of one run (issue 13): `mpirun -n N vibrobed run FILE` runs one simulation over N
// processes. A run started without a launcher, or with one rank, never initialises MPI and sees
// rank 0 of 1, so everything here is free for the common case: no function below makes an MPI
// call unless active().
//
// Who does what over ranks:
//   - every rank reads the pipeline and the packing, and builds every component;
//   - the DEM owns the particles of its slab (components/particles/dem/decomposition.hpp) and
//     presents the whole particle set, gathered, to the other components at their read ticks;
//   - only the root rank writes files and the log's progress lines (framework/scheduler/
//     run_driver.cpp: the other ranks set their components up without an OutputFiles).
//
// Failures. A ConfigError is every rank's: the same input gives it on every rank, and where a
// check depends on what only one rank sees (the results directory), all_or_none and on_root make
// every rank throw it. The root prints it and every rank exits with 2. Any other error (a
// RunError in a step, a failed write) may be met by one rank alone: that rank prints it and
// stops them all with abort_all, so no rank is left waiting in a collective.
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace vb {
class ConfigView;
}

namespace vb::parallel {

// Initialises MPI (MPI_THREAD_FUNNELED: OpenMP threads inside a rank, MPI from its main thread)
// when the environment says that a launcher started more than one rank (Open MPI's
// OMPI_COMM_WORLD_SIZE, PMI_SIZE, Slurm's SLURM_NTASKS with SLURM_PROCID). Idempotent.
void init_if_launched(int* argc, char*** argv);
// MPI_Finalize if init_if_launched initialised it.
void finalize();

bool active();      // MPI is initialised and the run has more than one rank
int rank();         // 0 without MPI
int size();         // 1 without MPI
inline bool is_root() { return rank() == 0; }
MPI_Comm comm();    // MPI_COMM_WORLD (only meaningful when active())

// Stops every rank (MPI_Abort) after this rank has printed `message` to stderr: a failure seen
// by one rank must never leave the others waiting in a collective.
[[noreturn]] void abort_all(const std::string& message, int code);

// ---- agreement between the ranks (collective when active()) ----------------------------------
// Runs `step` on every rank and makes a ConfigError that some ranks meet every rank's: each then
// throws it, with the message of the lowest rank that met one. `step` must come to its end on the
// ranks where it does not fail, for those that failed wait for them here. Other exceptions pass.
void all_or_none(const std::function<void()>& step);
// Runs `act` on the root alone once every rank has come here (so the root changes no file that
// another rank is still reading), then as all_or_none: its ConfigError is every rank's. Any other
// exception on the root stops every rank (abort_all).
void on_root(const std::function<void()>& act);
bool broadcast_from_root(bool value);  // the root's value, on every rank
int max_over_ranks(int value);

// Each of `values` over the ranks: on the root their min, mean and max, on the other ranks their
// own values (as if alone).
struct Spread {
  double min = 0.0, mean = 0.0, max = 0.0;
};
std::vector<Spread> spread_over_ranks(const std::vector<double>& values);

// Removes from the environment the variables init_if_launched reads, so that a process this one
// starts (`sweep` runs each run as its own `vibrobed run`) is a run of its own, not a rank.
void leave_launcher_environment();

// For the gas and the components on its grid, which are not decomposed yet (issue 13): over
// more than one rank every rank runs them whole, on the whole particle set that the DEM gathers
// for them, so all ranks hold the same gas, bitwise, and feed their DEM slabs the same fluid
// forces. Says so once in the log (from the root). Call it from the component's constructor.
void replicate_over_ranks(const ConfigView& component);

}  // namespace vb::parallel
