#pragma once
// A campaign across the processes of an MPI job (`mpirun -np N trellis sweep ...`): rank r runs the campaign's
// runs k with k % N == r through its own worker pool, sends each finished row to rank 0, and rank 0 alone
// writes runs.csv, summary.json and the figures, so that the result is the single-process one. Without an MPI
// launcher (or in a build without MPI) the cluster is this process alone: rank 0 of 1.
// MPI is initialised only when an MPI launcher started the process (Open MPI's OMPI_COMM_WORLD_SIZE or PMIx's
// PMIX_RANK in the environment), so that a plain `trellis sweep` never starts MPI's run-time.

#include <functional>
#include <string>
#include <vector>

namespace trellis::sweep {

class Cluster {
 public:
  Cluster();   // joins the MPI job when there is one
  ~Cluster();  // leaves it
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  // Whether an MPI launcher started this process (whether or not this build can join its job).
  static bool launched_by_mpi();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  // Rank 0's `flags` (one per run: already done) copied to every rank.
  void share(std::vector<char>& flags) const;
  // Rank 0's status code copied to every rank (so that all stop together when rank 0 refuses to start).
  int share(int status) const;
  // From a rank other than 0: one finished row, and that this rank has no more.
  void send_row(const std::string& row) const;
  void send_done() const;
  // On rank 0: hands every row that has arrived to `row`; returns the number of ranks that said they are done.
  int receive(const std::function<void(const std::string&)>& row) const;
  // Stops every rank of the job (an interrupted or failed campaign).
  [[noreturn]] void abort(int status) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialized_ = false;
};

}  // namespace trellis::sweep
