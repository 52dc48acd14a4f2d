#pragma once
/// \file test_support.hpp
/// What the law tests (tests/unit) share: the tolerance of a closed form and
/// a component-wise Vec3 comparison.
#include <gtest/gtest.h>

#include "icedem/core/vec3.hpp"

namespace icedem {

/// Round-off tolerance for closed-form results: a handful of double
/// operations on O(1) numbers, so a few ulps; 1e-12 relative leaves room for
/// that and nothing else (a wrong factor, sign or missing term is O(1)).
constexpr double kRel = 1e-12;

/// Every component of `a` within `tol` of `b`.
inline void expectVecNear(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace icedem
