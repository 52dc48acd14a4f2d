#pragma once
/// \file communicator.hpp
/// The only door to MPI for the rest of icedem: a communicator with the few
/// collectives the solver needs. mpi.h stays inside src/comm.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace icedem {

/// MPI_Init / MPI_Finalize for the life of main().
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

class Communicator {
 public:
  /// MPI_COMM_WORLD.
  static Communicator world();
  int rank() const { return m_rank; }
  int size() const { return m_size; }
  bool isRoot() const { return m_rank == 0; }
  /// Ranks on this node (MPI_Comm_split_type shared memory).
  int localSize() const;
  /// This rank's index among the ranks on its node (MPI_Comm_split_type
  /// shared memory): picks the GPU, local rank % device count.
  int localRank() const;

  void barrier() const;
  double maxAll(double v) const;
  double minAll(double v) const;
  int64_t sumAll(int64_t v) const;
  int64_t maxAll(int64_t v) const;
  /// Element-wise maxima (exact, the same on every rank).
  void maxAll(std::vector<double>& v) const;
  /// Element-wise integer sums (exact, so every rank gets the same result).
  void sumAll(std::vector<int64_t>& v) const;
  /// True on every rank if `flag` is true on any.
  bool anyAll(bool flag) const;
  std::vector<double> allgather(double v) const;
  void broadcast(std::vector<double>& v, int root) const;
  void broadcast(std::string& s, int root) const;
  /// Gathers variable-length double buffers to `root` (concatenated in rank order).
  std::vector<double> gatherv(const std::vector<double>& local, int root) const;
  /// Every rank's variable-length buffer to every rank (concatenated in rank order).
  std::vector<double> allgatherv(const std::vector<double>& local) const;
  /// Sends send[r] to rank r; returns what every rank sent here, in rank order.
  std::vector<double> alltoallv(const std::vector<std::vector<double>>& send) const;
  /// Exchanges with the left (rank-1) and right (rank+1) neighbours; a side
  /// without neighbour sends and receives nothing. Sizes travel first, so
  /// the receiver needs not know them (the rebuild's ghost lists); with
  /// sizes known on both sides, HaloExchange does it without that round
  /// and can overlap it with computation.
  void neighborExchange(const std::vector<double>& to_left, const std::vector<double>& to_right,
                        std::vector<double>& from_left, std::vector<double>& from_right) const;
  /// True when this MPI library says it accepts CUDA device buffers
  /// (Open MPI's MPIX_Query_cuda_support; false where it cannot tell).
  static bool cudaAware();
  /// Ends every rank at once (an error on one rank must never hang the others).
  [[noreturn]] void abort(int code) const;
  /// Seconds from a fixed point (MPI_Wtime).
  static double wtime();

 private:
  int m_rank = 0, m_size = 1;
};

}  // namespace icedem
