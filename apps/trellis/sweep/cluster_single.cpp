// The cluster of a build without MPI (cluster.h): this process alone, rank 0 of 1. Under mpirun such a build
// refuses to start (every process would run the whole campaign into one folder); --shard and `trellis sweep
// merge` split a campaign without MPI.

#include <cstdlib>

#include "apps/trellis/sweep/cluster.h"

namespace trellis::sweep {

bool Cluster::launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

Cluster::Cluster() = default;
Cluster::~Cluster() = default;
void Cluster::share(std::vector<char>&) const {}
int Cluster::share(int status) const { return status; }
void Cluster::send_row(const std::string&) const {}
void Cluster::send_done() const {}
int Cluster::receive(const std::function<void(const std::string&)>&) const { return 0; }
void Cluster::abort(int status) const { std::exit(status); }

}  // namespace trellis::sweep
