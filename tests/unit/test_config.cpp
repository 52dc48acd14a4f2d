// Case-file parsing, validation, overrides, round trip and documentation
// (src/config.cpp, docs/input-reference.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <toml.hpp>
#include <vector>

#include "icedem/config.hpp"

#ifndef ICEDEM_SOURCE_DIR
#error "tests/CMakeLists.txt must define ICEDEM_SOURCE_DIR"
#endif

using namespace icedem;

namespace {

const std::vector<std::string> kInputs = {"demo", "bohai_hybrid", "bohai_mohr_coulomb",
                                          "wind_turbine"};

std::string inputPath(const std::string& name) {
  return std::string(ICEDEM_SOURCE_DIR "/inputs/") + name + ".toml";
}

/// Parses and returns the error; fails the test if nothing was thrown.
ConfigError errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parseConfig(text, overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", "", "");
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// Every "section.key" that toTomlString writes.
std::vector<std::string> allKeys() {
  std::istringstream is(toTomlString(Config{}));
  const auto root = toml::parse<toml::discard_comments, std::map, std::vector>(is, "keys");
  std::vector<std::string> keys;
  for (const auto& [section, table] : root.as_table())
    for (const auto& kv : table.as_table()) keys.push_back(section + "." + kv.first);
  return keys;
}

}  // namespace

TEST(Config, EveryShippedInputParses) {
  for (const std::string& name : kInputs) {
    Config c;
    EXPECT_NO_THROW(c = loadConfig(inputPath(name))) << name;
    EXPECT_EQ(c.case_.name, name) << "case.name matches the file name";
  }
}

TEST(Config, ShippedInputsHoldTheirCaseValues) {
  const Config demo = loadConfig(inputPath("demo"));
  EXPECT_DOUBLE_EQ(demo.ice.length, 1.2);
  EXPECT_DOUBLE_EQ(demo.ice.width, 0.8);
  EXPECT_DOUBLE_EQ(demo.ice.speed, 0.5);
  EXPECT_DOUBLE_EQ(demo.ice.ramp_time, 0.05);
  EXPECT_FALSE(demo.pile.fixed);
  EXPECT_DOUBLE_EQ(demo.pile.mass, 400.0);
  EXPECT_DOUBLE_EQ(demo.pile.stiffness, 1.6e6);
  EXPECT_DOUBLE_EQ(demo.output.history_interval, 0.001);

  const Config bohai = loadConfig(inputPath("bohai_hybrid"));
  EXPECT_DOUBLE_EQ(bohai.ice.normal_stiffness, 1.72e7);
  EXPECT_DOUBLE_EQ(bohai.ice.shear_stiffness_ratio, 1.72e6 / 1.72e7);
  EXPECT_DOUBLE_EQ(bohai.pile.diameter, 1.0);
  EXPECT_TRUE(bohai.pile.fixed);
  EXPECT_EQ(bohai.bond.model, FailureModel::Hybrid);
  EXPECT_GE(bohai.ice.length, bohai.ice.speed * bohai.time.end_time + 2 * bohai.pile.diameter);

  const Config wt = loadConfig(inputPath("wind_turbine"));
  EXPECT_DOUBLE_EQ(wt.pile.mass, 7.69e5);
  EXPECT_DOUBLE_EQ(wt.pile.stiffness, 2.42e6);
  EXPECT_DOUBLE_EQ(wt.pile.damping_ratio, 0.15);
  EXPECT_DOUBLE_EQ(wt.pile.diameter, 5.5);
  EXPECT_DOUBLE_EQ(wt.bond.tensile_strength, 1.01e6);
  EXPECT_DOUBLE_EQ(wt.output.history_interval, 1.0 / 200.0);
  EXPECT_GE(wt.ice.width, 5 * wt.pile.diameter);
  EXPECT_GE(wt.ice.length, wt.ice.speed * wt.time.end_time + 2 * wt.pile.diameter);
}

TEST(Config, BohaiTwinsDifferOnlyInTheFailureModel) {
  Config h = loadConfig(inputPath("bohai_hybrid"));
  const Config mc = loadConfig(inputPath("bohai_mohr_coulomb"));
  EXPECT_EQ(mc.bond.model, FailureModel::MohrCoulomb);
  h.bond.model = FailureModel::MohrCoulomb;
  h.case_ = mc.case_;
  EXPECT_EQ(toTomlString(h), toTomlString(mc));
}

TEST(Config, EmptyTextGivesTheDefaults) {
  const Config c = parseConfig("");
  EXPECT_EQ(toTomlString(c), toTomlString(Config{}));
  EXPECT_DOUBLE_EQ(c.ice.poisson_ratio, 0.33);
  EXPECT_DOUBLE_EQ(c.pile.friction, 0.15);
}

TEST(Config, RoundTripIsExact) {
  Config c;
  c.case_.name = "round \"trip\" \\ test";
  c.case_.description = "line one\nline two\ttab";
  c.ice.length = 0.1 + 0.2;  // not representable in few digits
  c.ice.width = 1.0 / 3.0;
  c.ice.diameter = 4.48e-2;
  c.ice.youngs_modulus = 2.0 * 1.72e7 / (M_PI * 0.0224);
  c.ice.current_speed = -1.0;
  c.ice.boundary_rows = 7;
  c.bond.model = FailureModel::MohrCoulomb;
  c.bond.gic = 1e-300;
  c.pile.fixed = false;
  c.pile.mass = 7.69e5;
  c.pile.stiffness = 12345678901234.5;
  c.time.dt = std::nextafter(1.0e-5, 1.0);
  c.output.checkpoint_steps = std::numeric_limits<int64_t>::max();
  c.run.backend = BackendKind::Cuda;

  const Config r = parseConfig(toTomlString(c));
  EXPECT_EQ(r.case_.name, c.case_.name);
  EXPECT_EQ(r.case_.description, c.case_.description);
  EXPECT_EQ(r.ice.length, c.ice.length);  // bitwise, not near
  EXPECT_EQ(r.ice.width, c.ice.width);
  EXPECT_EQ(r.ice.diameter, c.ice.diameter);
  EXPECT_EQ(r.ice.youngs_modulus, c.ice.youngs_modulus);
  EXPECT_EQ(r.ice.current_speed, c.ice.current_speed);
  EXPECT_EQ(r.ice.boundary_rows, 7);
  EXPECT_EQ(r.bond.model, FailureModel::MohrCoulomb);
  EXPECT_EQ(r.bond.gic, 1e-300);
  EXPECT_FALSE(r.pile.fixed);
  EXPECT_EQ(r.pile.stiffness, c.pile.stiffness);
  EXPECT_EQ(r.time.dt, c.time.dt);
  EXPECT_EQ(r.output.checkpoint_steps, std::numeric_limits<int64_t>::max());
  EXPECT_EQ(r.run.backend, BackendKind::Cuda);
  EXPECT_EQ(toTomlString(r), toTomlString(c));
}

TEST(Config, ShippedInputsRoundTrip) {
  for (const std::string& name : kInputs) {
    const Config c = loadConfig(inputPath(name));
    EXPECT_EQ(toTomlString(parseConfig(toTomlString(c))), toTomlString(c)) << name;
  }
}

TEST(Config, TomlStringWritesEveryKeyWith17Digits) {
  const std::vector<std::string> keys = allKeys();
  EXPECT_EQ(keys.size(), 70u);  // the fields of config.hpp
  Config c;
  c.ice.speed = 0.1;
  EXPECT_TRUE(contains(toTomlString(c), "speed = 0.10000000000000001"));
}

TEST(Config, DefaultsDocumentedParseToTheDefaultsAndCommentEveryKey) {
  const std::string doc = defaultsDocumented();
  EXPECT_EQ(toTomlString(parseConfig(doc)), toTomlString(Config{}));
  std::istringstream lines(doc);
  std::string line, prev;
  int keys = 0;
  while (std::getline(lines, line)) {
    if (!line.empty() && line[0] != '#' && line[0] != '[') {
      ++keys;
      EXPECT_EQ(prev.rfind("# ", 0), 0u) << "no comment above " << line;
      EXPECT_TRUE(contains(prev, "Default:")) << prev;
      EXPECT_TRUE(contains(prev, "[")) << "no unit in " << prev;
    }
    prev = line;
  }
  EXPECT_EQ(keys, static_cast<int>(allKeys().size()));
  EXPECT_TRUE(contains(doc, "# sea ice density [kg/m^3]"));
}

TEST(Config, InputReferenceDocumentsEveryKey) {
  std::ifstream in(ICEDEM_SOURCE_DIR "/docs/input-reference.md");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const std::string& k : allKeys()) EXPECT_TRUE(contains(doc, "`" + k + "`")) << k;
  EXPECT_TRUE(contains(doc, "icedem config --defaults"));
}

TEST(Config, UnknownKeyIsAnErrorThatSuggestsTheClosestKey) {
  const ConfigError e = errorOf("[ice]\nelement_diamter = 0.04\n");
  EXPECT_EQ(e.key(), "ice.element_diamter");
  EXPECT_TRUE(contains(e.what(), "did you mean ice.element_diameter?")) << e.what();
}

TEST(Config, KeyInTheWrongSectionSuggestsTheRightOne) {
  const ConfigError e = errorOf("[ice]\ndrag_coefficient = 0.05\n");
  EXPECT_EQ(e.key(), "ice.drag_coefficient");
  EXPECT_TRUE(contains(e.what(), "water.drag_coefficient")) << e.what();
}

TEST(Config, UnknownSectionIsAnError) {
  const ConfigError e = errorOf("[icee]\nspeed = 0.2\n");
  EXPECT_EQ(e.key(), "icee");
  EXPECT_TRUE(contains(e.what(), "[ice]")) << e.what();
  EXPECT_EQ(errorOf("speed = 0.2\n").key(), "speed");
}

TEST(Config, WrongTypeIsAnError) {
  const ConfigError e = errorOf("[ice]\nspeed = \"fast\"\n");
  EXPECT_EQ(e.key(), "ice.speed");
  EXPECT_EQ(e.value(), "\"fast\"");
  EXPECT_TRUE(contains(e.what(), "got a string")) << e.what();
  EXPECT_EQ(errorOf("[ice]\nboundary_rows = 3.0\n").key(), "ice.boundary_rows");
  EXPECT_EQ(errorOf("[pile]\nfixed = 1\n").key(), "pile.fixed");
  EXPECT_EQ(errorOf("[case]\nname = 3\n").key(), "case.name");
  EXPECT_EQ(errorOf("[ice]\nlength = [1.0]\n").key(), "ice.length");
}

TEST(Config, IntegerIsAcceptedWhereAFloatIsExpected) {
  const Config c = parseConfig("[ice]\nlength = 30\n[time]\nend_time = 60\n");
  EXPECT_DOUBLE_EQ(c.ice.length, 30.0);
  EXPECT_DOUBLE_EQ(c.time.end_time, 60.0);
}

TEST(Config, NegativeQuantityIsAOneLineError) {
  const ConfigError e = errorOf("[ice]\nelement_diameter = -0.04\n");
  EXPECT_EQ(e.key(), "ice.element_diameter");
  EXPECT_EQ(e.value(), "-0.04");
  EXPECT_EQ(std::string(e.what()).rfind(
                "ice.element_diameter = -0.04: expected a length > 0 in metres", 0),
            0u)
      << e.what();
  EXPECT_FALSE(contains(e.what(), "\n"));
}

TEST(Config, ZeroOrOutOfRangeQuantitiesAreErrors) {
  EXPECT_EQ(errorOf("[time]\nend_time = 0\n").key(), "time.end_time");
  EXPECT_EQ(errorOf("[ice]\ndensity = 0.0\n").key(), "ice.density");
  EXPECT_EQ(errorOf("[bond]\ntensile_strength = -1\n").key(), "bond.tensile_strength");
  EXPECT_EQ(errorOf("[pile]\ndiameter = 0\n").key(), "pile.diameter");
  EXPECT_EQ(errorOf("[output]\nhistory_interval = 0\n").key(), "output.history_interval");
  EXPECT_EQ(errorOf("[ice]\nrestitution = 1.5\n").key(), "ice.restitution");
  EXPECT_EQ(errorOf("[ice]\npoisson_ratio = 0.5\n").key(), "ice.poisson_ratio");
  EXPECT_EQ(errorOf("[ice]\nboundary_rows = 0\n").key(), "ice.boundary_rows");
  EXPECT_EQ(errorOf("[ice]\nnormal_stiffness = -1e7\n").key(), "ice.normal_stiffness");
  EXPECT_EQ(errorOf("[ice]\nspeed = nan\n").key(), "ice.speed");
  EXPECT_EQ(errorOf("[ice]\nlength = inf\n").key(), "ice.length");
}

TEST(Config, SentinelsBelowZeroAreAccepted) {
  const Config c = parseConfig("[pile]\ngap = -1\ny = -1\nrotational_damping_ratio = -1\n");
  EXPECT_DOUBLE_EQ(c.pile.gap, -1.0);
  EXPECT_DOUBLE_EQ(c.pile.rot_damping_ratio, -1.0);
}

TEST(Config, EnumsAreValidated) {
  EXPECT_EQ(parseConfig("[bond]\nmodel = \"mohr_coulomb\"\n").bond.model,
            FailureModel::MohrCoulomb);
  EXPECT_EQ(parseConfig("[run]\nbackend = \"cuda\"\n").run.backend, BackendKind::Cuda);
  const ConfigError e = errorOf("[bond]\nmodel = \"coulomb\"\n");
  EXPECT_EQ(e.key(), "bond.model");
  EXPECT_TRUE(contains(e.what(), "\"hybrid\" or \"mohr_coulomb\"")) << e.what();
  EXPECT_EQ(errorOf("[run]\nbackend = \"gpu\"\n").key(), "run.backend");
}

TEST(Config, SyntaxErrorIsAOneLineConfigError) {
  const ConfigError e = errorOf("[ice\nspeed = 0.2\n");
  EXPECT_EQ(e.key(), "case file");
  EXPECT_TRUE(contains(e.what(), "TOML syntax error")) << e.what();
  EXPECT_FALSE(contains(e.what(), "\n"));
}

TEST(Config, MissingFileIsAConfigError) {
  try {
    loadConfig(ICEDEM_SOURCE_DIR "/inputs/no_such_case.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "case file");
    EXPECT_TRUE(contains(e.value(), "no_such_case.toml"));
  }
}

TEST(Config, SetOverridesParseTomlValues) {
  const Config c = parseConfig("[ice]\nspeed = 0.2\n",
                               {"ice.speed=0.04", "bond.model=mohr_coulomb", "pile.fixed=false",
                                "ice.length = 30", "case.name=\"quoted\"", "run.backend=cuda"});
  EXPECT_DOUBLE_EQ(c.ice.speed, 0.04);  // the override wins over the file
  EXPECT_EQ(c.bond.model, FailureModel::MohrCoulomb);
  EXPECT_FALSE(c.pile.fixed);
  EXPECT_DOUBLE_EQ(c.ice.length, 30.0);
  EXPECT_EQ(c.case_.name, "quoted");
  EXPECT_EQ(c.run.backend, BackendKind::Cuda);
  EXPECT_EQ(parseConfig("", {"case.name=my run"}).case_.name, "my run");
}

TEST(Config, LaterOverrideWins) {
  EXPECT_DOUBLE_EQ(parseConfig("", {"ice.speed=0.1", "ice.speed=1.0"}).ice.speed, 1.0);
}

TEST(Config, SetOverrideErrors) {
  ConfigError e = errorOf("", {"ice.sped=0.04"});
  EXPECT_EQ(e.key(), "ice.sped");
  EXPECT_TRUE(contains(e.what(), "ice.speed")) << e.what();
  e = errorOf("", {"ice.speed=fast"});
  EXPECT_EQ(e.key(), "ice.speed");
  EXPECT_EQ(e.value(), "fast");
  EXPECT_EQ(errorOf("", {"ice.speed=-0.2"}).key(), "ice.speed");
  EXPECT_EQ(errorOf("", {"pile.fixed=yes"}).key(), "pile.fixed");
  EXPECT_EQ(errorOf("", {"bond.model=coulomb"}).key(), "bond.model");
  EXPECT_EQ(errorOf("", {"ice.speed"}).key(), "--set");
}
