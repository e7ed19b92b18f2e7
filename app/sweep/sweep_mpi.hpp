// The MPI side of `magchain sweep` (CMake option MAGCHAIN_MPI): rank 0 coordinates
// (app/sweep_runner.hpp) and runs trials on its own threads too; every other rank serves
// the trials it is sent on its worker threads and sends each outcome back. Only the main
// thread of a rank calls MPI (MPI_THREAD_FUNNELED). Messages are JSON text: an assignment
// {N, ratio}, an outcome (app/sweep_trial.hpp), a stop.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "app/sweep/sweep_runner.hpp"

namespace magchain {

// Whether this process was started by mpirun/mpiexec or srun (the launchers' variables);
// a sweep started otherwise does not touch MPI.
bool launched_by_mpi();
// The rank from the launcher's variables, before MPI is initialised (0 when not launched).
int launcher_rank();
bool built_with_mpi();

class MpiSweep {
 public:
  // Initialises MPI; throws std::runtime_error when this build has no MPI.
  MpiSweep(int* argc, char*** argv);
  ~MpiSweep();
  MpiSweep(const MpiSweep&) = delete;
  MpiSweep& operator=(const MpiSweep&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  int ranks_on_node() const { return on_node_; }
  // Rank 0's text, on every rank.
  std::string broadcast(const std::string& text) const;
  // Every rank's value, at rank 0 (empty elsewhere).
  std::vector<int> gather(int value) const;
  // Rank 0: the slots of every rank, `local` being its own; slots[r]: rank r's threads.
  std::unique_ptr<TrialPool> pool(LocalTrialPool& local, const std::vector<int>& slots) const;
  // Ranks above 0: run what rank 0 sends until it says stop.
  void serve(LocalTrialPool& local) const;
  // Rank 0, at the end (also after a failure): tells every other rank to stop.
  void stop_workers() const;
  // Ends every rank at once (an error the coordinator cannot recover from).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0, size_ = 1, on_node_ = 1;
};

}  // namespace magchain
