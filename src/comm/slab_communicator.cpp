#include "icedem/comm/slab_communicator.hpp"

#include <algorithm>

#include "icedem/kernels/pack.hpp"

namespace icedem {

namespace {

/// A PileContribution travels as four doubles: the gid (exact as a word),
/// fx, fy, mz.
constexpr size_t kPileWords = 4;

}  // namespace

SlabCommunicator::SlabCommunicator(const Communicator& comm, const SlabDecomposition& decomp,
                                   ParticleSystem& particles)
    : m_comm(comm),
      m_decomp(decomp),
      m_ps(particles),
      m_halo(std::make_unique<HaloExchange>(comm)) {}

int64_t SlabCommunicator::migrate() {
  if (m_comm.size() == 1) return 0;
  const int n = m_ps.nOwned(), me = m_comm.rank();
  const double* x = m_ps.ownedX();
  std::vector<std::vector<int32_t>> to(static_cast<size_t>(m_comm.size()));
  std::vector<int32_t> keep;
  keep.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int dest = m_decomp.owner(x[i]);
    if (dest != me)
      to[static_cast<size_t>(dest)].push_back(i);
    else
      keep.push_back(i);
  }
  std::vector<std::vector<double>> send(static_cast<size_t>(m_comm.size()));
  for (size_t r = 0; r < to.size(); ++r)
    if (!to[r].empty()) m_ps.packParticles(to[r], send[r]);
  const std::vector<double> recv = m_comm.alltoallv(send);
  const int arriving = static_cast<int>(recv.size() / kParticleRecordWords);
  if (static_cast<int>(keep.size()) < n || arriving > 0) m_ps.replaceOwned(keep, recv);
  return arriving;
}

void SlabCommunicator::exchangeGhosts(double width) {
  const int n = m_ps.nOwned(), me = m_comm.rank();
  m_ghost_left.clear();
  m_ghost_right.clear();
  m_ghosts_from_left = 0;
  m_ps.resizeGhosts(0);
  if (m_comm.size() == 1) return;
  const double lo = m_decomp.lo(me), hi = m_decomp.hi(me);
  const double* x = m_ps.ownedX();
  for (int i = 0; i < n; ++i) {
    if (me > 0 && x[i] < lo + width) m_ghost_left.push_back(i);
    if (me + 1 < m_comm.size() && x[i] >= hi - width) m_ghost_right.push_back(i);
  }
  // Counts are new: they travel with the records.
  m_ps.packGhosts(m_ghost_left, m_ghost_to_l);
  m_ps.packGhosts(m_ghost_right, m_ghost_to_r);
  m_comm.neighborExchange(m_ghost_to_l, m_ghost_to_r, m_ghost_from_l, m_ghost_from_r);
  m_ghosts_from_left = static_cast<int>(m_ghost_from_l.size() / kGhostRecordWords);
  const int nr = static_cast<int>(m_ghost_from_r.size() / kGhostRecordWords);
  m_ps.resizeGhosts(m_ghosts_from_left + nr);
  m_ps.unpackGhosts(n, m_ghost_from_l);
  m_ps.unpackGhosts(n + m_ghosts_from_left, m_ghost_from_r);
}

void SlabCommunicator::beginGhostUpdate() {
  // The counts are the last rebuild's on both sides: no size round. The
  // buffers are the backend's (device memory for a CUDA-aware MPI).
  const int n = m_ps.nOwned();
  const int nl = m_ghosts_from_left, nr = m_ps.nTotal() - n - m_ghosts_from_left;
  const int w = kGhostRecordWords;
  const double* sl = m_ps.packGhostRefresh(0, m_ghost_left);
  const double* sr = m_ps.packGhostRefresh(1, m_ghost_right);
  double* rl = m_ps.ghostRefreshBuffer(0, nl);
  double* rr = m_ps.ghostRefreshBuffer(1, nr);
  m_halo->start(sl, static_cast<int>(m_ghost_left.size()) * w, sr,
                static_cast<int>(m_ghost_right.size()) * w, rl, nl * w, rr, nr * w);
}

void SlabCommunicator::finishGhostUpdate() {
  m_halo->finish();
  const int n = m_ps.nOwned();
  const int nl = m_ghosts_from_left, nr = m_ps.nTotal() - n - m_ghosts_from_left;
  m_ps.unpackGhostRefresh(0, n, nl);
  m_ps.unpackGhostRefresh(1, n + nl, nr);
}

std::vector<PileContribution> SlabCommunicator::allgatherPile(
    const std::vector<PileContribution>& mine) const {
  if (m_comm.size() == 1) return mine;
  std::vector<double> flat;
  flat.reserve(mine.size() * kPileWords);
  for (const PileContribution& p : mine)
    flat.insert(flat.end(), {wordFromInt(p.gid), p.fx, p.fy, p.mz});
  const std::vector<double> all = m_comm.allgatherv(flat);
  std::vector<PileContribution> out;
  out.reserve(all.size() / kPileWords);
  for (size_t k = 0; k + kPileWords <= all.size(); k += kPileWords)
    out.push_back({intFromWord(all[k]), all[k + 1], all[k + 2], all[k + 3]});
  std::sort(out.begin(), out.end(),
            [](const PileContribution& a, const PileContribution& b) { return a.gid < b.gid; });
  return out;
}

RebuildCheck SlabCommunicator::agree(const RebuildCheck& mine) const {
  if (m_comm.size() == 1) return mine;
  std::vector<double> v = {mine.excess2, mine.overrun, mine.speed2, mine.force2};
  m_comm.maxAll(v);
  return RebuildCheck{v[0], v[1], v[2], v[3]};
}

StepCounts SlabCommunicator::sum(const StepCounts& mine) const {
  if (m_comm.size() == 1) return mine;
  std::vector<int64_t> v = {mine.failures, mine.failures_shear, mine.failures_instant,
                            mine.overflow, mine.missing,        mine.touching};
  m_comm.sumAll(v);
  StepCounts s;
  s.failures = v[0];
  s.failures_shear = v[1];
  s.failures_instant = v[2];
  s.overflow = v[3];
  s.missing = v[4];
  s.touching = v[5];
  return s;
}

}  // namespace icedem
