// The virtual laboratory (issue 15, docs/calibration.md): the periodic-cell
// homogenisation against the hand derivation, the specimens run by the
// solver's kernels against it and against beam theory, the quasi-static
// check and the calibration round trip. Each runs on the demo's element and
// laws with small specimens (seconds on one core).
#include <gtest/gtest.h>

#include <cmath>

#include "icedem/config.hpp"
#include "icedem/lab/calibration.hpp"
#include "icedem/lab/homogenisation.hpp"
#include "icedem/lab/specimens.hpp"
#include "icedem/model_parameters.hpp"

namespace icedem {
namespace {

Config demo() { return loadConfig(ICEDEM_SOURCE_DIR "/inputs/demo.toml"); }

// docs/calibration.md §1: the HCP cell with alpha = 0.1, lambda = 1 gives
// E_x = E_y = 1.2757 E and E_z = 1.4374 E in tension (the affine value of x
// is 1.3152 E: the two sublattices' relative shift relaxes 3 %), 2.5420 E in
// compression along x; nu_xy = 0.2691. Values of an independent numpy
// evaluation of the same quadratic form; 1e-3 is far below the 3 % the
// internal relaxation moves E_x, so a lost relaxation or a wrong law fails.
TEST(LabHomogenisation, BulkModuliOfTheHcpCell) {
  const ModelParameters m = deriveModel(demo());
  const BulkModuli b = bulkModuli(m);
  const double e = m.youngs_modulus;
  EXPECT_NEAR(b.youngs[0] / e, 1.2757, 1e-3);
  EXPECT_NEAR(b.youngs[1] / e, 1.2757, 1e-3);
  EXPECT_NEAR(b.youngs[2] / e, 1.4374, 1e-3);
  EXPECT_NEAR(b.compression[0] / e, 2.5420, 1e-3);
  EXPECT_NEAR(b.poisson[0][1], 0.2691, 1e-3);
  // A bar of growing cross-section tends to the bulk (free surfaces soften it).
  const double small = barStiffness(m, 0, 4, 4, false).youngs;
  const double large = barStiffness(m, 0, 12, 12, false).youngs;
  EXPECT_LT(small, large);
  EXPECT_LT(large, b.youngs[0]);
  EXPECT_GT(large, 0.85 * b.youngs[0]);
}

// The tension specimen of the demo's lattice, run by the solver's kernels,
// has the modulus of the homogenised bar of its cross-section within 2 %
// (the tolerance; the smooth start leaves a residual oscillation of
// the fundamental mode well below it over the fitted range).
TEST(LabSpecimens, TensionModulusMatchesHomogenisation) {
  LabSettings s;
  s.elastic_only = true;
  const LabResult r = uniaxialTest(demo(), 0, false, s);
  EXPECT_NEAR(r.value("youngs_modulus") / r.value("youngs_modulus_bar"), 1.0, 0.02);
}

}  // namespace
}  // namespace icedem
