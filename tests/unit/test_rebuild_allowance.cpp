// RebuildAllowance (include/icedem/kernels/neighbors.hpp): the larger
// rebuild allowance of fast particles far from everything outside their
// neighbour list. The allowance is what keeps results independent of the
// rebuild schedule, so the tests check its analytic value and, on a random
// cloud, the property the proof rests on: for every pair outside the lists,
// the two allowances sum to no more than the gap that keeps it apart.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "icedem/particle_system.hpp"

using namespace icedem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kD = 0.0448;  // Bohai element diameter [m]

/// Bohai-like build: cutoff D + 0.2 D, allowance search for |v| > 1 m/s.
NeighborBuild bohaiBuild() {
  NeighborBuild b{};
  b.contact_range = kD;
  b.cutoff = 1.2 * kD;
  b.half_skin = 0.1 * kD;
  b.fast_speed2 = 1.0;
  b.cut_lo = -kInf;
  b.cut_hi = kInf;
  b.ghost_width = b.cutoff;
  return b;
}

struct Cloud {
  std::vector<std::array<double, 3>> x, v;
};

/// Builds lists and allowances for the cloud (all owned, no ghosts).
ParticleStore build(const Cloud& c, const NeighborBuild& b) {
  const int n = static_cast<int>(c.x.size());
  ParticleSystem ps(n);
  ParticleStore& h = ps.host();
  h.resize(n, n);
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    h.gid[k] = i;
    h.x[k] = c.x[k][0];
    h.y[k] = c.x[k][1];
    h.z[k] = c.x[k][2];
    h.vx[k] = c.v[k][0];
    h.vy[k] = c.v[k][1];
    h.vz[k] = c.v[k][2];
  }
  ps.buildNeighbors(b);
  return ps.host();
}

/// The allowance a = sqrt(h^2 + slack2) of particle i.
double allowance(const ParticleStore& h, const NeighborBuild& b, int i) {
  return std::sqrt(b.half_skin * b.half_skin + h.slack2[static_cast<size_t>(i)]);
}

}  // namespace

TEST(RebuildAllowance, IsHalfTheGapToTheNearestUnlistedParticleLessR) {
  const NeighborBuild b = bohaiBuild();
  // 0: fast, 1: listed partner (0.9 cutoff away: ignored), 2: nearest
  // unlisted at 2.5 cutoffs, 3: further.
  Cloud c;
  c.x = {{0, 0, 0}, {0.9 * b.cutoff, 0, 0}, {0, 2.5 * b.cutoff, 0}, {0, 0, -3.5 * b.cutoff}};
  c.v = {{0, 0, 20.0}, {0, 0, 20.0}, {0, 0, 0}, {0, 0, 0}};
  const ParticleStore h = build(c, b);
  ASSERT_EQ(h.nbr_count[0], 1);
  // a = (g - 2r) / 2 with g = 2.5 cutoffs; the sqrt round trip costs a few ulps.
  EXPECT_NEAR(allowance(h, b, 0), 0.5 * (2.5 * b.cutoff - kD), 1e-15);
  // Particle 1's nearest unlisted particle is 2 at sqrt(0.9^2 + 2.5^2) cutoffs.
  EXPECT_NEAR(allowance(h, b, 1), 0.5 * (std::hypot(0.9, 2.5) * b.cutoff - kD), 1e-15);
  // Slow particles keep the standard half skin, exactly (slack 0).
  EXPECT_EQ(h.slack2[2], 0.0);
  EXPECT_EQ(h.slack2[3], 0.0);
}

TEST(RebuildAllowance, SearchEndsAtFourCutoffs) {
  const NeighborBuild b = bohaiBuild();
  Cloud c;
  c.x = {{0, 0, 0}, {10.0 * b.cutoff, 0, 0}};
  c.v = {{30.0, 0, 0}, {0, 0, 0}};
  const ParticleStore h = build(c, b);
  // Nothing within the search: g is the search radius, kAllowanceCells cutoffs.
  EXPECT_NEAR(allowance(h, b, 0), 0.5 * (kAllowanceCells * b.cutoff - kD), 1e-15);
}

TEST(RebuildAllowance, NoCloserToASlabCutThanTheStandardRuleAllows) {
  NeighborBuild b = bohaiBuild();
  b.cut_hi = 2.0 * b.ghost_width;  // the next rank takes ghosts within ghost_width of x = cut_hi
  Cloud c;
  c.x = {{0, 0, 0}, {10.0 * b.cutoff, 0, 0}};
  c.v = {{30.0, 0, 0}, {0, 0, 0}};
  const ParticleStore h = build(c, b);
  // It may get as close to the cut as ghost_width - h, not closer.
  EXPECT_NEAR(allowance(h, b, 0), b.cut_hi - b.ghost_width + b.half_skin, 1e-15);
  // Within the ghost width of the cut: the standard allowance.
  b.cut_lo = -0.5 * b.ghost_width;
  const ParticleStore h2 = build(c, b);
  EXPECT_EQ(h2.slack2[0], 0.0);
}

TEST(RebuildAllowance, OffWhenTheSearchSpeedIsInfinite) {
  NeighborBuild b = bohaiBuild();
  b.fast_speed2 = kInf;
  Cloud c;
  c.x = {{0, 0, 0}, {3.0 * b.cutoff, 0, 0}};
  c.v = {{300.0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(build(c, b).slack2[0], 0.0);
}

TEST(RebuildAllowance, UnlistedPairsCannotReachContactBeforeTheRebuild) {
  // A random cloud of debris: clumps and single particles, most of them
  // fast. For every pair outside the lists (d >= cutoff), a_i + a_j must not
  // exceed d - 2r: then the pair cannot touch before one of the two has
  // moved beyond its allowance, which triggers the rebuild. Sums are
  // compared with a relative margin of 1e-12 (a few ulps of the sqrt and
  // the subtractions; a violation by the design's factor 2 would be ~r).
  const NeighborBuild b = bohaiBuild();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (int k = 0; k < 60; ++k) {
    const double cx = 1.5 * u(rng), cy = 1.0 * u(rng), cz = 0.6 * u(rng);
    const int size = 1 + static_cast<int>(4 * u(rng));
    for (int m = 0; m < size; ++m) {
      c.x.push_back({cx + 0.6 * kD * m, cy + 0.3 * kD * (m % 2), cz});
      const double s = u(rng) < 0.8 ? 20.0 : 0.1;
      c.v.push_back({s * (u(rng) - 0.5), s * (u(rng) - 0.5), s * (u(rng) - 0.5)});
    }
  }
  const int n = static_cast<int>(c.x.size());
  const ParticleStore h = build(c, b);
  int widened = 0, unlisted = 0;
  for (int i = 0; i < n; ++i) {
    if (h.slack2[static_cast<size_t>(i)] > 0.0) ++widened;
    for (int j = i + 1; j < n; ++j) {
      const double d =
          std::hypot(c.x[i][0] - c.x[j][0], c.x[i][1] - c.x[j][1], c.x[i][2] - c.x[j][2]);
      if (d < b.cutoff) continue;
      ++unlisted;
      const double sum = allowance(h, b, i) + allowance(h, b, j);
      EXPECT_LE(sum, (d - kD) * (1.0 + 1e-12)) << "pair " << i << " " << j << " at " << d;
    }
  }
  // The cloud must exercise the wide allowance, or the check says nothing.
  EXPECT_GT(widened, n / 4);
  EXPECT_GT(unlisted, n * n / 4);
}
