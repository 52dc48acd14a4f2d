#pragma once
/// \file halo_exchange.hpp
/// One exchange of records with the left (rank - 1) and right (rank + 1)
/// slab neighbours, in two halves: start() posts the receives and the
/// sends and returns at once, finish() waits for them. Between the two the
/// caller computes what needs no ghost (the interior particles' forces), so
/// the records travel while it does. A side without a neighbour sends and
/// receives nothing. The buffers may be device memory when the MPI library
/// is CUDA-aware (Communicator::cudaAware()); they must stay untouched from
/// start() to finish().
#include <memory>

#include "icedem/comm/communicator.hpp"

namespace icedem {

class HaloExchange {
 public:
  explicit HaloExchange(const Communicator& comm);
  /// Waits for an exchange still in flight: MPI must never be left writing
  /// into a buffer that is about to be freed.
  ~HaloExchange();
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;

  /// Counts are in doubles and known on both sides (the per-step ghost
  /// refresh sends what the last rebuild agreed on). Throws std::logic_error
  /// if an exchange is already in flight.
  void start(const double* to_left, int n_to_left, const double* to_right, int n_to_right,
             double* from_left, int n_from_left, double* from_right, int n_from_right);
  /// Waits for the exchange started last; nothing to do when none is in flight.
  void finish();

 private:
  struct Requests;
  std::unique_ptr<Requests> m_req;
  int m_left, m_right;
  bool m_in_flight = false;
};

}  // namespace icedem
