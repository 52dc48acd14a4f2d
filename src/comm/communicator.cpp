#include "icedem/comm/communicator.hpp"

#include <mpi.h>

#include "icedem/comm/halo_exchange.hpp"
#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>  // Open MPI: MPIX_Query_cuda_support
#endif

#include <cstdlib>

namespace icedem {

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

Communicator Communicator::world() {
  Communicator c;
  MPI_Comm_rank(MPI_COMM_WORLD, &c.m_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &c.m_size);
  return c;
}

int Communicator::localSize() const {
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, m_rank, MPI_INFO_NULL, &local);
  int n = 1;
  MPI_Comm_size(local, &n);
  MPI_Comm_free(&local);
  return n;
}

int Communicator::localRank() const {
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, m_rank, MPI_INFO_NULL, &local);
  int r = 0;
  MPI_Comm_rank(local, &r);
  MPI_Comm_free(&local);
  return r;
}

void Communicator::barrier() const { MPI_Barrier(MPI_COMM_WORLD); }

double Communicator::maxAll(double v) const {
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

double Communicator::minAll(double v) const {
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return r;
}

int64_t Communicator::sumAll(int64_t v) const {
  int64_t r = v;
  MPI_Allreduce(&v, &r, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return r;
}

int64_t Communicator::maxAll(int64_t v) const {
  int64_t r = v;
  MPI_Allreduce(&v, &r, 1, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

void Communicator::maxAll(std::vector<double>& v) const {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_MAX,
                MPI_COMM_WORLD);
}

void Communicator::sumAll(std::vector<int64_t>& v) const {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_INT64_T, MPI_SUM,
                MPI_COMM_WORLD);
}

bool Communicator::anyAll(bool flag) const {
  int f = flag ? 1 : 0, r = 0;
  MPI_Allreduce(&f, &r, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return r != 0;
}

std::vector<double> Communicator::allgather(double v) const {
  std::vector<double> out(static_cast<size_t>(m_size));
  MPI_Allgather(&v, 1, MPI_DOUBLE, out.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
  return out;
}

void Communicator::broadcast(std::vector<double>& v, int root) const {
  int64_t n = static_cast<int64_t>(v.size());
  MPI_Bcast(&n, 1, MPI_INT64_T, root, MPI_COMM_WORLD);
  v.resize(static_cast<size_t>(n));
  if (n > 0) MPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, root, MPI_COMM_WORLD);
}

void Communicator::broadcast(std::string& s, int root) const {
  int64_t n = static_cast<int64_t>(s.size());
  MPI_Bcast(&n, 1, MPI_INT64_T, root, MPI_COMM_WORLD);
  s.resize(static_cast<size_t>(n));
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
}

std::vector<double> Communicator::gatherv(const std::vector<double>& local, int root) const {
  int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<size_t>(m_size), 0), displs(static_cast<size_t>(m_size), 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD);
  std::vector<double> out;
  if (m_rank == root) {
    int total = 0;
    for (int r = 0; r < m_size; ++r) {
      displs[static_cast<size_t>(r)] = total;
      total += counts[static_cast<size_t>(r)];
    }
    out.resize(static_cast<size_t>(total));
  }
  MPI_Gatherv(local.data(), n, MPI_DOUBLE, out.data(), counts.data(), displs.data(), MPI_DOUBLE,
              root, MPI_COMM_WORLD);
  return out;
}

std::vector<double> Communicator::allgatherv(const std::vector<double>& local) const {
  int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<size_t>(m_size), 0), displs(static_cast<size_t>(m_size), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < m_size; ++r) {
    displs[static_cast<size_t>(r)] = total;
    total += counts[static_cast<size_t>(r)];
  }
  std::vector<double> out(static_cast<size_t>(total));
  MPI_Allgatherv(local.data(), n, MPI_DOUBLE, out.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 MPI_COMM_WORLD);
  return out;
}

std::vector<double> Communicator::alltoallv(const std::vector<std::vector<double>>& send) const {
  const size_t p = static_cast<size_t>(m_size);
  std::vector<int> scount(p), sdispl(p), rcount(p), rdispl(p);
  std::vector<double> sbuf;
  for (size_t r = 0; r < p; ++r) {
    scount[r] = static_cast<int>(send[r].size());
    sdispl[r] = static_cast<int>(sbuf.size());
    sbuf.insert(sbuf.end(), send[r].begin(), send[r].end());
  }
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (size_t r = 0; r < p; ++r) {
    rdispl[r] = total;
    total += rcount[r];
  }
  std::vector<double> out(static_cast<size_t>(total));
  MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_DOUBLE, out.data(), rcount.data(),
                rdispl.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  return out;
}

void Communicator::neighborExchange(const std::vector<double>& to_left,
                                    const std::vector<double>& to_right,
                                    std::vector<double>& from_left,
                                    std::vector<double>& from_right) const {
  const int left = m_rank > 0 ? m_rank - 1 : MPI_PROC_NULL;
  const int right = m_rank + 1 < m_size ? m_rank + 1 : MPI_PROC_NULL;
  // Sizes first, then payloads; PROC_NULL sides complete at once with count 0.
  int64_t nl = static_cast<int64_t>(to_left.size()), nr = static_cast<int64_t>(to_right.size());
  int64_t gl = 0, gr = 0;
  MPI_Request req[4];
  MPI_Irecv(&gl, 1, MPI_INT64_T, left, 11, MPI_COMM_WORLD, &req[0]);
  MPI_Irecv(&gr, 1, MPI_INT64_T, right, 12, MPI_COMM_WORLD, &req[1]);
  MPI_Isend(&nl, 1, MPI_INT64_T, left, 12, MPI_COMM_WORLD, &req[2]);
  MPI_Isend(&nr, 1, MPI_INT64_T, right, 11, MPI_COMM_WORLD, &req[3]);
  MPI_Waitall(4, req, MPI_STATUSES_IGNORE);
  from_left.resize(left == MPI_PROC_NULL ? 0 : static_cast<size_t>(gl));
  from_right.resize(right == MPI_PROC_NULL ? 0 : static_cast<size_t>(gr));
  HaloExchange h(*this);
  h.start(to_left.data(), static_cast<int>(to_left.size()), to_right.data(),
          static_cast<int>(to_right.size()), from_left.data(), static_cast<int>(from_left.size()),
          from_right.data(), static_cast<int>(from_right.size()));
  h.finish();
}

bool Communicator::cudaAware() {
#if defined(MPIX_CUDA_AWARE_SUPPORT)
  // The compile-time macro says what the headers were built with; the call
  // what the library loaded at run time supports.
  return MPIX_Query_cuda_support() == 1;
#else
  return false;
#endif
}

void Communicator::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

double Communicator::wtime() { return MPI_Wtime(); }

}  // namespace icedem
