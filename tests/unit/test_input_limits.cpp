// Input limits (issue 19): what no single key's range catches is refused with
// the key named, and `icedem info` counts the sheet without building it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "icedem/config.hpp"
#include "icedem/hcp_lattice.hpp"
#include "icedem/ice_feed.hpp"
#include "icedem/input_limits.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/physics/bond_state.hpp"

using namespace icedem;

namespace {

Config sheet(double length, double width, double thickness, int boundary_rows) {
  Config c;
  c.ice.length = length;
  c.ice.width = width;
  c.ice.thickness = thickness;
  c.ice.diameter = 0.0448;
  c.ice.boundary_rows = boundary_rows;
  c.ice.normal_stiffness = 1.72e7;
  return c;
}

/// The key of the ConfigError that checkInputLimits raises; "" if none.
std::string refusedKey(const Config& c) {
  try {
    checkInputLimits(c, deriveModel(c));
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "";
}

}  // namespace

// countAll counts two ends and one middle window times the middle's width:
// exact only if every middle window is alike. Compared with the sheet built
// whole, bond for bond, on sheets of every layer count and boundary width
// (and one too short for windows).
TEST(InputLimits, LatticeCountsWithoutBuildingEqualTheBuiltSheet) {
  const struct {
    double l, w, h;
    int nb;
  } sheets[] = {{0.3, 0.2, 0.07, 3},
                {1.0, 0.4, 0.18, 3},
                {1.33, 0.31, 0.03, 1},
                {0.9, 0.5, 0.11, 2},
                {2.05, 0.2, 0.25, 4}};
  for (const auto& s : sheets) {
    const Config c = sheet(s.l, s.w, s.h, s.nb);
    const HcpLattice lat(c, deriveModel(c));
    int64_t bonds = 0, boundary = 0;
    lat.countAll(bonds, boundary);
    ParticleStore all;
    lat.generate(-1e300, 1e300, all);
    int64_t slots = 0, flagged = 0;
    for (int i = 0; i < all.nOwned(); ++i) {
      for (int b = 0; b < kMaxBonds; ++b)
        slots += all.bond_status[i * kMaxBonds + b] == kBondIntact;
      flagged += (all.flags[i] & kFlagBoundary) != 0;
    }
    EXPECT_EQ(bonds, slots / 2) << "L = " << s.l << " W = " << s.w << " H = " << s.h;
    EXPECT_EQ(boundary, flagged) << "L = " << s.l << " W = " << s.w << " H = " << s.h;
  }
}

TEST(InputLimits, SheetSizeIsTheLatticeOfHcpLattice) {
  for (const char* name : {"bohai_hybrid", "demo", "wind_turbine"}) {
    const Config c = loadConfig(std::string(ICEDEM_SOURCE_DIR) + "/inputs/" + name + ".toml");
    const HcpLattice lat(c, deriveModel(c));
    const SheetSize s = sheetSize(c);
    EXPECT_EQ(s.nx, lat.nx()) << name;
    EXPECT_EQ(s.ny, lat.ny()) << name;
    EXPECT_EQ(s.nz, lat.nz()) << name;
    EXPECT_EQ(s.count, static_cast<double>(lat.count())) << name;
  }
}

TEST(InputLimits, ShippedCasesPass) {
  for (const char* name : {"bohai_hybrid", "bohai_mohr_coulomb", "demo", "wind_turbine"}) {
    const Config c = loadConfig(std::string(ICEDEM_SOURCE_DIR) + "/inputs/" + name + ".toml");
    EXPECT_EQ(refusedKey(c), "") << name;
  }
}

TEST(InputLimits, AbsurdValuesAreRefusedNamingTheirKey) {
  const Config ok = sheet(1.0, 0.4, 0.18, 3);
  ASSERT_EQ(refusedKey(ok), "");
  Config c = ok;
  c.time.dt = 1e-300;  // below the stability bound, but 1e300 steps
  EXPECT_EQ(refusedKey(c), "time.dt");
  c = ok;
  c.time.end_time = 1e300;
  EXPECT_EQ(refusedKey(c), "time.end_time");
  c = ok;
  c.ice.density = 1e-300;  // the time step underflows
  EXPECT_EQ(refusedKey(c), "ice.density");
  c = ok;
  c.ice.speed = 1e300;
  EXPECT_EQ(refusedKey(c), "ice.speed");
  // 0.05 D per step is the limit: just below passes, just above not.
  const double dt = deriveModel(ok).dt;
  c.ice.speed = 0.049 * ok.ice.diameter / dt;
  EXPECT_EQ(refusedKey(c), "");
  c.ice.speed = 0.051 * ok.ice.diameter / dt;
  EXPECT_EQ(refusedKey(c), "ice.speed");
  c = ok;
  c.ice.thickness = 0.4 * ok.ice.diameter * 0.8165;  // below half a layer spacing
  EXPECT_EQ(refusedKey(c), "ice.thickness");
  c.ice.thickness = 0.6 * ok.ice.diameter * 0.8165;  // one layer, with a warning
  EXPECT_EQ(refusedKey(c), "");
  {
    // One layer, whatever its thickness, warns (it does not crush:
    // docs/validation.md) and names the way out; two layers do not.
    const auto oneLayer = [](const Config& k) {
      std::vector<std::string> w;
      for (const std::string& line : inputWarnings(k, deriveModel(k)))
        if (line.find("one layer") != std::string::npos) w.push_back(line);
      return w;
    };
    ASSERT_EQ(oneLayer(c).size(), 1u);
    EXPECT_NE(oneLayer(c)[0].find("ice.layers >= 2"), std::string::npos) << oneLayer(c)[0];
    c.ice.thickness = ok.ice.diameter;  // round(1 / sqrt(2/3)) = 1 layer, as thick as D
    EXPECT_EQ(oneLayer(c).size(), 1u);
    c.ice.layers = 2;
    EXPECT_TRUE(oneLayer(c).empty());
    EXPECT_TRUE(oneLayer(ok).empty());  // 0.18 m of 4.48 cm elements: 5 layers
  }
  c = ok;
  c.pile.y = 0.4 + 0.5 * c.pile.diameter + 0.01;  // beside the sheet
  EXPECT_EQ(refusedKey(c), "pile.y");
  c.pile.y = 0.3;  // on the sheet, partly beside it: a warning only
  EXPECT_EQ(refusedKey(c), "");
  c = ok;
  c.case_.description = std::string(8193, 'x');
  EXPECT_EQ(refusedKey(c), "case.description");
  c.case_.description = std::string(8192, 'x');
  EXPECT_EQ(refusedKey(c), "");
  c = ok;
  c.ice.length = c.ice.width = 1e9;  // 2.2e10 columns: no int holds the index
  EXPECT_EQ(refusedKey(c), "ice.element_diameter");
}

TEST(InputLimits, MemoryEstimateAgainstWhatIsAvailable) {
  const Config c = sheet(20.0, 10.0, 0.18, 3);  // the Bohai sheet: 594,000 elements
  const double need1 = estimatedBytesPerRank(sheetSize(c).count, 1);
  // At least the state of every element (1,988 checkpoint bytes each).
  EXPECT_GT(need1, 1988.0 * 594000);
  // Per rank it falls with the ranks, down to the gid map every rank holds.
  EXPECT_LT(estimatedBytesPerRank(sheetSize(c).count, 4), 0.3 * need1);
  EXPECT_NO_THROW(checkMemory(c, 1, 1.01 * need1));
  EXPECT_NO_THROW(checkMemory(c, 1, -1.0));  // unknown: no verdict
  try {
    checkMemory(c, 1, 0.99 * need1);
    FAIL() << "a sheet larger than the memory was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("GB are available per rank"), std::string::npos);
  }
  EXPECT_GT(availableBytesPerRank(1), 0.0);  // /proc/meminfo is readable here
  EXPECT_NEAR(availableBytesPerRank(4), availableBytesPerRank(1) / 4,
              0.05 * availableBytesPerRank(1));
}

// With ice.feed a run holds the fed domain, not the sheet: up to a domain
// full of ice down to the clearing line, and every gid fed by t_end in each
// rank's map. A memory between the sheet's need and the fed domain's is
// refused with feed and accepted without.
TEST(InputLimits, MemoryEstimateOfAFedDomain) {
  Config c = sheet(20.0, 10.0, 0.18, 3);
  const SheetSize plain = sheetSize(c);
  EXPECT_EQ(plain.peak, plain.count);
  EXPECT_EQ(plain.gids, plain.count);
  c.ice.feed = true;
  c.ice.speed = 0.5;
  c.time.end_time = 20.0;  // 10 m of ice through the domain
  const SheetSize fed = sheetSize(c);
  EXPECT_EQ(fed.count, plain.count);
  const double sheet_x = c.ice.boundary_rows * c.ice.diameter + c.ice.length;
  // Exact ratios of the definitions (no rounding beyond a double's).
  EXPECT_DOUBLE_EQ(fed.peak, plain.count * domainLengthWithFeed(c) / sheet_x);
  EXPECT_GT(fed.peak, plain.count);
  const double columns = std::floor(0.5 * 20.0 / c.ice.diameter) + 1.0;
  EXPECT_DOUBLE_EQ(fed.gids, plain.count + columns * fed.ny * fed.nz);
  const double need_sheet = estimatedBytesPerRank(plain.count, 1);
  const double need_fed = estimatedBytesPerRank(fed.peak, 1, fed.gids);
  ASSERT_GT(need_fed, 1.1 * need_sheet);
  const double between = 0.5 * (need_sheet + need_fed);
  EXPECT_THROW(checkMemory(c, 1, between), ConfigError);
  c.ice.feed = false;
  EXPECT_NO_THROW(checkMemory(c, 1, between));
}
