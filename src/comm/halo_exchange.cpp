#include "icedem/comm/halo_exchange.hpp"

#include <mpi.h>

#include <stdexcept>

namespace icedem {

struct HaloExchange::Requests {
  MPI_Request r[4];
};

HaloExchange::HaloExchange(const Communicator& comm)
    : m_req(std::make_unique<Requests>()),
      m_left(comm.rank() > 0 ? comm.rank() - 1 : MPI_PROC_NULL),
      m_right(comm.rank() + 1 < comm.size() ? comm.rank() + 1 : MPI_PROC_NULL) {}

HaloExchange::~HaloExchange() { finish(); }

void HaloExchange::start(const double* to_left, int n_to_left, const double* to_right,
                         int n_to_right, double* from_left, int n_from_left, double* from_right,
                         int n_from_right) {
  if (m_in_flight)
    throw std::logic_error("HaloExchange::start: the previous exchange was not finished");
  // Receives first, so an eager send finds its buffer posted. Tag 15
  // travels rightwards, 16 leftwards.
  MPI_Irecv(from_left, m_left == MPI_PROC_NULL ? 0 : n_from_left, MPI_DOUBLE, m_left, 15,
            MPI_COMM_WORLD, &m_req->r[0]);
  MPI_Irecv(from_right, m_right == MPI_PROC_NULL ? 0 : n_from_right, MPI_DOUBLE, m_right, 16,
            MPI_COMM_WORLD, &m_req->r[1]);
  MPI_Isend(to_left, m_left == MPI_PROC_NULL ? 0 : n_to_left, MPI_DOUBLE, m_left, 16,
            MPI_COMM_WORLD, &m_req->r[2]);
  MPI_Isend(to_right, m_right == MPI_PROC_NULL ? 0 : n_to_right, MPI_DOUBLE, m_right, 15,
            MPI_COMM_WORLD, &m_req->r[3]);
  m_in_flight = true;
}

void HaloExchange::finish() {
  if (!m_in_flight) return;
  MPI_Waitall(4, m_req->r, MPI_STATUSES_IGNORE);
  m_in_flight = false;
}

}  // namespace icedem
