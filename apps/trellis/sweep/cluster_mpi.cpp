// The cluster over MPI (cluster.h); built when CMake finds MPI.

// The C API only: Open MPI's mpi.h otherwise declares its deprecated C++ bindings, which libmpi does not hold.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdlib>

#include "apps/trellis/sweep/cluster.h"

namespace trellis::sweep {
namespace {

constexpr int kRowTag = 1;
constexpr int kDoneTag = 2;

}  // namespace

bool Cluster::launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

Cluster::Cluster() {
  if (!launched_by_mpi()) return;
  MPI_Init(nullptr, nullptr);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Cluster::~Cluster() {
  if (initialized_) MPI_Finalize();
}

void Cluster::share(std::vector<char>& flags) const {
  if (!distributed()) return;
  unsigned long long n = flags.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  flags.resize(n);
  // In pieces of at most 1 GiB: MPI counts are ints.
  for (std::size_t at = 0; at < flags.size(); at += std::size_t{1} << 30) {
    const auto count = static_cast<int>(std::min<std::size_t>(flags.size() - at, std::size_t{1} << 30));
    MPI_Bcast(flags.data() + at, count, MPI_CHAR, 0, MPI_COMM_WORLD);
  }
}

int Cluster::share(int status) const {
  if (distributed()) MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

void Cluster::send_row(const std::string& row) const {
  MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kRowTag, MPI_COMM_WORLD);
}

void Cluster::send_done() const { MPI_Send(nullptr, 0, MPI_CHAR, 0, kDoneTag, MPI_COMM_WORLD); }

int Cluster::receive(const std::function<void(const std::string&)>& row) const {
  int done = 0;
  if (!distributed()) return done;
  while (true) {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return done;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string text(static_cast<std::size_t>(count), '\0');
    MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kDoneTag) ++done;
    else row(text);
  }
}

void Cluster::abort(int status) const {
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

}  // namespace trellis::sweep
