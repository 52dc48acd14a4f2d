// The virtual laboratory (issue 15, docs/calibration.md): the periodic-cell
// homogenisation against the hand derivation, the specimens run by the
// solver's kernels against it and against beam theory, the quasi-static
// check and the calibration round trip. Each runs on the demo's element and
// laws with small specimens (seconds on one core).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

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
  const double large = barStiffness(m, 0, 8, 8, false).youngs;
  EXPECT_LT(small, large);
  EXPECT_LT(large, b.youngs[0]);
  EXPECT_GT(large, 0.8 * b.youngs[0]);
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

// The cantilever of the demo's lattice (2 layers, 4 rows, 24 columns: the
// clamp 2 columns, 21.5 D free) under a small tip load: the tip deflection
// within 5 % of Timoshenko's with the homogenised bending stiffness of its
// cross-section (contacts closed on the compressed side). The lattice's
// discrete clamp adds a root compliance of about 0.3 D of length (1.041 at
// 24 columns, 1.055 at 18: docs/calibration.md §2.3), so the beam is not
// made shorter; 5 % is the tolerance. With the open-lattice EI
// (contacts ignored) it reads 0.85.
TEST(LabSpecimens, CantileverMatchesBeamTheory) {
  const LabResult r = cantileverTest(demo(), LabSettings{});
  EXPECT_EQ(r.value("bond_failures"), 0.0);
  EXPECT_NEAR(r.value("deflection_ratio"), 1.0, 0.05);
}

// Quasi-static: halving the loading rate changes the tensile strength by
// less than 2 % (the criterion; 40 transits of the bar wave to the
// failure strain). A smaller specimen than the default keeps it cheap.
TEST(LabSpecimens, HalvedRateChangesStrengthLittle) {
  LabSettings s;
  s.length_sites = 16;
  s.width_sites = 4;
  const double full = uniaxialTest(demo(), 0, false, s).value("strength");
  s.rate_scale = 0.5;
  const double half = uniaxialTest(demo(), 0, false, s).value("strength");
  EXPECT_GT(full, 0.0);
  EXPECT_NEAR(half / full, 1.0, 0.02);
}

// The round trip: the properties a known parameter set gives are the
// targets of a calibration that starts from another set; it must find the
// known set again within 3 % (the tolerance). Small specimens and 4
// times the rate keep it cheap: the round trip needs the relation to be the
// same function both ways, not quasi-static.
TEST(LabCalibration, RoundTripRecoversKnownParameters) {
  LabSettings s;
  s.length_sites = 8;  // tension strip 8 columns, beam 16 (span 13 D), prism 9 x 4 x 4
  s.width_sites = 4;
  s.rate_scale = 4.0;
  const Config known = demo();  // kn 1.72e7 N/m, sigma_t = c = 0.5 MPa
  LabSettings elastic = s;
  elastic.elastic_only = true;
  CalibrationTargets t;
  t.youngs = uniaxialTest(known, 0, false, elastic).value("youngs_modulus");
  t.compressive = uniaxialTest(known, 0, true, s).value("strength");
  t.flexural = bendingTest(known, s).value("flexural_strength");
  Config start = known;
  start.ice.normal_stiffness *= 1.3;
  start.bond.tensile_strength *= 0.85;
  start.bond.cohesion *= 1.15;
  const CalibrationResult r = calibrate(start, t, s);
  for (const std::string& line : r.log) std::printf("%s\n", line.c_str());
  EXPECT_EQ(r.stiffness_key, "ice.normal_stiffness");
  EXPECT_NEAR(r.stiffness / known.ice.normal_stiffness, 1.0, 0.03);
  EXPECT_NEAR(r.tensile_strength / known.bond.tensile_strength, 1.0, 0.03);
  EXPECT_NEAR(r.cohesion / known.bond.cohesion, 1.0, 0.03);
  EXPECT_LT(r.residual, 0.01);
}

TEST(LabCalibration, BadTargetsAreRefusedWithTheKey) {
  EXPECT_THROW(parseTargets({"youngs=-1"}), ConfigError);
  EXPECT_THROW(parseTargets({"strength=1e6"}), ConfigError);
  EXPECT_THROW(parseTargets({"compressive"}), ConfigError);
  EXPECT_THROW(parseTargets({}), ConfigError);
  try {
    parseTargets({"flexural=abc"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "--target");
    EXPECT_EQ(e.value(), "flexural=abc");
  }
  const CalibrationTargets t = parseTargets({"youngs=6e8", "compressive=2.3e6"});
  EXPECT_EQ(t.youngs, 6e8);
  EXPECT_EQ(t.compressive, 2.3e6);
  EXPECT_EQ(t.flexural, 0.0);
}

}  // namespace
}  // namespace icedem
