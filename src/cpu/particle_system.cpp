#include "icedem/particle_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "icedem/config.hpp"
#include "icedem/core/for_each_host.hpp"
#include "icedem/kernels/feed.hpp"
#include "icedem/kernels/forces.hpp"
#include "icedem/kernels/integrate.hpp"
#include "icedem/kernels/neighbors.hpp"
#include "icedem/kernels/pack.hpp"
#include "icedem/kernels/pair_forces.hpp"
#include "icedem/kernels/pile_update.hpp"
#include "icedem/launch_tuning.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace icedem {

ParticleSystem::ParticleSystem(int64_t global_count)
    : m_global_count(global_count),
      m_local_of_gid(static_cast<size_t>(global_count), -1),
      m_fused(launch_tuning::environmentFlag(
          "ICEDEM_CPU_FUSED", true,
          "1: the CPU's pairs and gathers in one sweep, 0: two passes; the same bits")),
      m_lanes(bondLanesFromEnvironment()) {}

bool fusedSweepAvx2Runs() {
#if defined(ICEDEM_HAVE_AVX2_SWEEP)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

int ParticleSystem::bondLanesFromEnvironment() {
  const int widest = fusedSweepAvx2Runs() ? 4 : 2;
  // The knob this one replaced: not silently ignored.
  if (const char* old = std::getenv("ICEDEM_CPU_PACKED"); old && *old)
    throw ConfigError("ICEDEM_CPU_PACKED", "\"" + std::string(old) + "\"",
                      "is no longer read: ICEDEM_CPU_LANES chooses the bonds a time (1, 2 or 4; "
                      "PACKED=0 was 1, PACKED=1 was 2); unset ICEDEM_CPU_PACKED");
  const char* v = std::getenv("ICEDEM_CPU_LANES");
  if (!v || !*v) return widest;
  const std::string s = v;
  if (s == "1" || s == "2") return s == "1" ? 1 : 2;
  if (s == "4") {
    if (widest == 4) return 4;
    throw ConfigError("ICEDEM_CPU_LANES", "\"4\"",
#if defined(ICEDEM_HAVE_AVX2_SWEEP)
                      "needs a processor with AVX2, which this one is not; use 2 or unset it");
#else
                      "needs the AVX2 build of the sweep, which this build (not x86-64, or a "
                      "compiler without -mavx2) lacks; use 2 or unset it");
#endif
  }
  throw ConfigError("ICEDEM_CPU_LANES", "\"" + s + "\"",
                    "must be 1, 2 or 4 (the fused sweep's bonds one, two or four at a time in "
                    "packed doubles, the same bits; 4 needs AVX2); unset it for the widest this "
                    "processor runs (" +
                        std::to_string(widest) + ")");
}

void ParticleSystem::setBondLanes(int lanes) {
  if (lanes != 1 && lanes != 2 && !(lanes == 4 && fusedSweepAvx2Runs()))
    throw std::invalid_argument("setBondLanes: " + std::to_string(lanes) +
                                " lanes (1, 2, or 4 where fusedSweepAvx2Runs())");
  m_lanes = lanes;
}

void ParticleSystem::kickDrift(const StepParams& s, double speed_mid) {
  ParticleView v = m_host.view();
  forEachHost(v.n_owned, KickDrift{v, s, speed_mid});
}

void ParticleSystem::computeForces(const StepParams& s, ForcePart part) {
  ParticleView v = m_host.view();
  // Each pair once (kernels/pair_forces.hpp: the same bits as ComputeForces
  // on every particle), pairs of the part's evaluating particles first.
  if (!m_pairs.builtFor(v.n_owned, v.n_total))
    throw std::logic_error("computeForces: the pair lists are not those of the particles");
  if (part != ForcePart::Halo) m_pairs.beginStep();
  const PairView q = m_pairs.view();
  const int first = part == ForcePart::Halo ? 1 : 0, last = part == ForcePart::Interior ? 1 : 2;
  if (m_fused) {
    fusedForces(FusedForces{v, s, q, m_pairs.schedule(), m_lanes}, m_pairs.positionBegin(first),
                m_pairs.positionBegin(last));
    return;
  }
  const int b0 = m_pairs.bondBegin(first), b1 = m_pairs.bondBegin(last);
  const int c0 = m_pairs.contactBegin(first), c1 = m_pairs.contactBegin(last);
  forEachHost(b1 - b0, OffsetBy<BondPairPass>{b0, BondPairPass{v, s, q}});
  forEachHost(c1 - c0, OffsetBy<ContactPairPass>{c0, ContactPairPass{v, s, q}});
  if (part == ForcePart::All) {
    forEachHost(v.n_owned, GatherForces{v, s, q, nullptr});
    return;
  }
  const std::vector<int32_t>& list = m_part_list[forcePartIndex(part)];
  forEachHost(static_cast<int>(list.size()), GatherForces{v, s, q, list.data()});
}

void ParticleSystem::fusedForces(const FusedForces& body, int first, int last) {
  // Chunks of positions, one a thread (kernels/pair_forces.hpp: why each
  // particle is gathered once, for any count), run last to first.
  const int n = last - first;
  int chunks = m_fused_chunks;
  if (chunks <= 0) {
    chunks = 1;
#ifdef _OPENMP
    if (n > kHostParallelMin) chunks = omp_get_max_threads();
#endif
  }
  auto begin = [&](int c) {
    return first + static_cast<int>(static_cast<int64_t>(n) * c / chunks);
  };
#pragma omp parallel for schedule(static) if (n > kHostParallelMin)
  for (int c = 0; c < chunks; ++c) {
    const int r = chunks - 1 - c;
#if defined(ICEDEM_HAVE_AVX2_SWEEP)
    if (body.lanes == 4) {
      fusedSweepAvx2(body, begin(r), begin(r + 1), r == 0 ? first : begin(r));
      continue;
    }
#endif
    body.sweep(begin(r), begin(r + 1), r == 0 ? first : begin(r));
  }
#pragma omp parallel for schedule(static) if (n > kHostParallelMin)
  for (int c = 0; c < chunks; ++c) {
    const int r = chunks - 1 - c;
    body.deferred(begin(r), begin(r + 1), r == 0 ? first : begin(r));
  }
}

std::vector<int32_t> ParticleSystem::forcePartList(ForcePart part) {
  if (part == ForcePart::All) {
    std::vector<int32_t> all(static_cast<size_t>(nOwned()));
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int32_t>(i);
    return all;
  }
  return m_part_list[forcePartIndex(part)];
}

void ParticleSystem::kick(const StepParams& s) {
  ParticleView v = m_host.view();
  forEachHost(v.n_owned, Kick{v, s});
}

namespace {
/// The largest value a per-particle body writes over the owned particles.
template <class Body>
double maxOverOwned(const ParticleView& v, std::vector<double>& scratch) {
  scratch.resize(static_cast<size_t>(v.n_owned));
  forEachHost(v.n_owned, Body{v, scratch.data()});
  double m = 0.0;
  for (double d : scratch) m = std::max(m, d);
  return m;
}
}  // namespace

double ParticleSystem::maxDisplacementSq() {
  return maxOverOwned<DisplacementSq>(m_host.view(), m_scratch);
}

double ParticleSystem::maxSpeedSq() { return maxOverOwned<SpeedSq>(m_host.view(), m_scratch); }

RebuildCheck ParticleSystem::rebuildCheck(double half_skin) {
  ParticleView v = m_host.view();
  RebuildCheck c;
  c.excess2 = maxDisplacementSq();
  c.speed2 = maxSpeedSq();
  c.force2 = maxOverOwned<ForceSq>(v, m_scratch);
  // The overrun is negative while there is room: its maximum starts at -inf.
  m_scratch.resize(static_cast<size_t>(v.n_owned));
  forEachHost(v.n_owned, AllowanceOverrun{v, half_skin * half_skin, m_scratch.data()});
  c.overrun = -HUGE_VAL;
  for (double d : m_scratch) c.overrun = std::max(c.overrun, d);
  return c;
}

StepCounts ParticleSystem::counts() {
  StepCounts c;
  const int n = m_host.nOwned();
  for (int i = 0; i < n; ++i) {
    const int tally = m_host.failures[static_cast<size_t>(i)];
    c.failures += tallyTotal(tally);
    c.failures_shear += tallyShear(tally);
    c.failures_instant += tallyInstant(tally);
    c.overflow += m_host.overflow[static_cast<size_t>(i)];
    c.missing += m_host.missing[static_cast<size_t>(i)];
    c.touching += m_host.pile_touch[static_cast<size_t>(i)];
  }
  return c;
}

void ParticleSystem::tallyCounts() {
  const StepCounts c = counts();
  m_tally.failures += c.failures;
  m_tally.failures_shear += c.failures_shear;
  m_tally.failures_instant += c.failures_instant;
  m_tally.overflow += c.overflow;
  m_tally.missing += c.missing;
  m_tally.touching = c.touching;
}

StepCounts ParticleSystem::takeCounts() {
  const StepCounts c = m_tally;
  m_tally = StepCounts{};
  m_tally.touching = c.touching;  // a state, not a sum: a second take sees it too
  return c;
}

void ParticleSystem::advancePile(double dt_finish, double dt_begin) {
  m_touching.clear();
  const int n = m_host.nOwned();
  for (int i = 0; i < n; ++i)
    if (m_host.pile_touch[static_cast<size_t>(i)]) m_touching.push_back(i);
  const int count = static_cast<int>(m_touching.size());
  forEachHost(1,
              AdvancePile{m_host.view(), m_touching.data(), &count, &m_pile, dt_finish, dt_begin});
}

std::vector<PileContribution> ParticleSystem::pileContributions() {
  std::vector<PileContribution> out;
  const int n = m_host.nOwned();
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (m_host.pile_touch[k])
      out.push_back({m_host.gid[k], m_host.pile_fx[k], m_host.pile_fy[k], m_host.pile_mz[k]});
  }
  std::sort(out.begin(), out.end(),
            [](const PileContribution& a, const PileContribution& b) { return a.gid < b.gid; });
  return out;
}

int64_t ParticleSystem::buildNeighbors(const NeighborBuild& nb) {
  const double cutoff = nb.cutoff;
  ParticleView v = m_host.view();
  const int nt = v.n_total;
  // Global-id map over owned and ghosts.
  std::fill(m_local_of_gid.begin(), m_local_of_gid.end(), -1);
  forEachHost(nt, MapGlobalIds{v, m_local_of_gid.data()});
  forEachHost(v.n_owned, ResolveBondPartners{v, m_local_of_gid.data(), false});

  // Cell grid over the particles' bounding box, cell edge = cutoff.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int i = 0; i < nt; ++i) {
    const double c[3] = {v.x[i], v.y[i], v.z[i]};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], c[d]);
      hi[d] = std::max(hi[d], c[d]);
    }
  }
  if (nt == 0) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0.0;
  CellGridView g = makeCellGrid(lo, hi, cutoff, nt);
  const int ncell = g.nx * g.ny * g.nz;
  m_cell.resize(static_cast<size_t>(nt));
  forEachHost(nt, CellIndex{v, g, m_cell.data()});
  // Counting sort by cell (stable: equal cells keep index order).
  m_cell_start.assign(static_cast<size_t>(ncell) + 1, 0);
  for (int i = 0; i < nt; ++i)
    ++m_cell_start[static_cast<size_t>(m_cell[static_cast<size_t>(i)]) + 1];
  for (int c = 0; c < ncell; ++c)
    m_cell_start[static_cast<size_t>(c) + 1] += m_cell_start[static_cast<size_t>(c)];
  m_cell_particles.resize(static_cast<size_t>(nt));
  {
    std::vector<int32_t> fill(m_cell_start.begin(), m_cell_start.end() - 1);
    for (int i = 0; i < nt; ++i)
      m_cell_particles[static_cast<size_t>(
          fill[static_cast<size_t>(m_cell[static_cast<size_t>(i)])]++)] = i;
  }
  g.cell_start = m_cell_start.data();
  g.cell_particles = m_cell_particles.data();
  forEachHost(v.n_owned, BuildNeighbors{v, g, cutoff * cutoff});
  forEachHost(v.n_owned, RebuildAllowance{v, g, nb});
  const size_t no = static_cast<size_t>(v.n_owned);
  m_halo_mark.resize(no);
  m_interior_mark.resize(no);
  forEachHost(v.n_owned, MarkHaloDependent{v, m_halo_mark.data(), m_interior_mark.data()});
  for (std::vector<int32_t>& l : m_part_list) l.clear();
  for (size_t i = 0; i < no; ++i) m_part_list[m_halo_mark[i]].push_back(static_cast<int32_t>(i));
  m_pairs.build(v, m_halo_mark.data());
  m_owned_in_gid_order = true;
  for (int i = 1; i < v.n_owned && m_owned_in_gid_order; ++i)
    m_owned_in_gid_order = v.gid[i - 1] < v.gid[i];
  int64_t over = 0;
  for (int i = 0; i < v.n_owned; ++i) over += v.overflow[i];
  return over;
}

namespace {

/// Moves every array of particle `from` to index `to` (to < from; both
/// owned), the work arrays too, as the GPU's compaction does.
void copyParticle(ParticleStore& s, int from, int to) {
  const size_t f = static_cast<size_t>(from), t = static_cast<size_t>(to);
#define ICEDEM_ARRAY(name, T, empty, slots, rows) \
  for (size_t k = 0; k < (slots); ++k) s.name[t * (slots) + k] = s.name[f * (slots) + k];
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
}

}  // namespace

void ParticleSystem::packParticles(const std::vector<int32_t>& idx, std::vector<double>& out) {
  out.resize(idx.size() * kParticleRecordWords);
  forEachHost(static_cast<int>(idx.size()), PackParticles{m_host.view(), idx.data(), out.data()});
}

void ParticleSystem::replaceOwned(const std::vector<int32_t>& keep,
                                  const std::vector<double>& arrivals) {
  m_pairs.invalidate();
  const int kept = static_cast<int>(keep.size());
  for (int k = 0; k < kept; ++k)
    if (keep[static_cast<size_t>(k)] != k) copyParticle(m_host, keep[static_cast<size_t>(k)], k);
  const int arriving = static_cast<int>(arrivals.size() / kParticleRecordWords);
  m_host.resize(kept, kept);
  m_host.resize(kept + arriving, kept + arriving);
  if (arriving > 0) forEachHost(arriving, UnpackParticles{m_host.view(), kept, arrivals.data()});
}

void ParticleSystem::resizeGhosts(int n_ghosts) {
  m_pairs.invalidate();
  m_host.resize(m_host.nOwned(), m_host.nOwned() + n_ghosts);
}

void ParticleSystem::packGhosts(const std::vector<int32_t>& idx, std::vector<double>& out) {
  out.resize(idx.size() * kGhostRecordWords);
  forEachHost(static_cast<int>(idx.size()), PackGhosts{m_host.view(), idx.data(), out.data()});
}

const double* ParticleSystem::packGhostRefresh(int side, const std::vector<int32_t>& idx) {
  packGhosts(idx, m_refresh_out[side & 1]);
  return m_refresh_out[side & 1].data();
}

double* ParticleSystem::ghostRefreshBuffer(int side, int n) {
  std::vector<double>& in = m_refresh_in[side & 1];
  in.resize(static_cast<size_t>(n) * kGhostRecordWords);
  return in.data();
}

void ParticleSystem::unpackGhostRefresh(int side, int first, int n) {
  forEachHost(n, UnpackGhosts{m_host.view(), first, m_refresh_in[side & 1].data()});
}

void ParticleSystem::clearMarks(const ClearRule& r, std::vector<int32_t>& marks) {
  marks.resize(static_cast<size_t>(m_host.nOwned()));
  forEachHost(m_host.nOwned(), ClearMark{m_host.view(), r, marks.data()});
}

void ParticleSystem::applyFeedEdit(const FeedEditLists& e) {
  forEachHost(m_host.nOwned(),
              FeedEdit{m_host.view(), e.removed.data(), static_cast<int>(e.removed.size()),
                       e.add_gid.data(), e.add_partner.data(), static_cast<int>(e.add_gid.size()),
                       e.release_lo, e.release_hi, e.layers, e.row_lo, e.row_hi});
}

void ParticleSystem::growGidSpace(int64_t n) {
  if (n <= m_global_count) return;
  m_global_count = n;
  m_local_of_gid.assign(static_cast<size_t>(n), -1);
}

void ParticleSystem::unpackGhosts(int first, const std::vector<double>& in) {
  const int n = static_cast<int>(in.size() / kGhostRecordWords);
  forEachHost(n, UnpackGhosts{m_host.view(), first, in.data()});
}

}  // namespace icedem
