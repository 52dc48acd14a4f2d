// The clearing rule of endless ice (docs/physics.md §10): which elements a
// feed event removes. ClearMark is the one body both backends run.
#include <gtest/gtest.h>

#include <vector>

#include "icedem/kernels/feed.hpp"
#include "icedem/particle_store.hpp"

namespace icedem {
namespace {

struct Element {
  double x, y;
  bool driven;
};

std::vector<int32_t> marks(const std::vector<Element>& els, const ClearRule& r) {
  ParticleStore h;
  const int n = static_cast<int>(els.size());
  h.resize(n, n);
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    h.gid[k] = i;
    h.x[k] = els[k].x;
    h.y[k] = els[k].y;
    h.z[k] = 0.0;
    h.flags[k] = els[k].driven ? kFlagBoundary : 0;
  }
  std::vector<int32_t> out(static_cast<size_t>(n), -1);
  const ParticleView v = h.view();
  for (int i = 0; i < n; ++i) ClearMark{v, r, out.data()}(i);
  return out;
}

// A sheet within |y| <= 5 m, cleared past x = 10 m, the pile axis at x = 5 m,
// fragments beyond 2 m of it; x_up: the feed zone's edge.
ClearRule ruleWithFeedZone(double x_up) {
  ClearRule r{};
  r.x_down = 10.0;
  r.y_lo = -5.0;
  r.y_hi = 5.0;
  r.x_up = x_up;
  r.axis_x = 5.0;
  r.axis_y = 0.0;
  r.frag_r = 2.0;
  return r;
}

// The feed zone: at a feed event the new column is created at the sheet's
// x- edge; an element that is not driven and lies within D of it (or
// upstream) was thrown there from the crushing zone and is removed, so no
// new element is created overlapping it (the 0.2 m/s wind turbine run that
// found this: a free element 0.10 m from a new site, D = 0.2 m, thrown out
// at 204 m/s three steps later). Driven elements there are the sheet's own
// boundary rows and stay.
TEST(FeedClearing, DebrisInTheFeedZoneGoesTheDrivenRowsStay) {
  const ClearRule r = ruleWithFeedZone(-0.2);
  const std::vector<int32_t> m = marks({{-0.38, 4.9, false},  // debris beside the driven rows
                                        {-0.30, 1.0, true},   // the newest driven column
                                        {-0.19, 1.0, false},  // the sheet, just downstream
                                        {-28.0, 0.0, false},  // thrown far upstream
                                        {10.5, 0.0, false},   // past the clearing line
                                        {0.0, 5.1, true},     // outside laterally, driven or not
                                        {8.0, 0.0, false}},   // downstream, far from the axis
                                       r);
  EXPECT_EQ(m, (std::vector<int32_t>{1, 0, 0, 1, 1, 1, 2}));
}

// Without a feed event due the rule's x_up is -inf: nothing is cleared for
// lying upstream, as before the feed zone was cleared.
TEST(FeedClearing, NoFeedZoneNoUpstreamClearing) {
  const ClearRule r = ruleWithFeedZone(-1e300);
  EXPECT_EQ(marks({{-28.0, 0.0, false}, {-0.3, 0.0, false}}, r), (std::vector<int32_t>{0, 0}));
}

}  // namespace
}  // namespace icedem
