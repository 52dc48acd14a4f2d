// The host half of the GPU launch tuner (include/icedem/launch_tuning.hpp)
// with fake environments and fake timings: the knobs and their validation,
// the precedence, the choice from measured times, the cache key and file.
// The CUDA half (cuda/gpu_autotune.cu) is tested by
// GpuBackend.TunedLaunchGivesTheSameBits (emulated here, on a GPU there).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "icedem/config.hpp"
#include "icedem/launch_tuning.hpp"

using namespace icedem;
using namespace icedem::launch_tuning;
namespace fs = std::filesystem;

namespace {

/// A fake environment: only the variables given.
Environment fakeEnv(std::map<std::string, std::string> vars) {
  return [vars](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

/// The ConfigError's message for this environment ("" if none is thrown).
std::string knobError(std::map<std::string, std::string> vars) {
  try {
    readKnobs(fakeEnv(std::move(vars)));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("icedem_launch_tuning_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

CacheKey someKey() {
  CacheKey k;
  k.device = "NVIDIA H100 80GB HBM3";
  k.cc_major = 9;
  k.cc_minor = 0;
  k.multiprocessors = 132;
  k.size_bucket = sizeBucket(594000);
  k.arithmetic = "exact (--fmad=false)";
  k.build = "icedem 0.1.0 (test)";
  return k;
}

/// Fake launch times [ms]: candidate k takes base[k], with +-0.2 % noise.
std::vector<std::vector<double>> fakeTimes(const std::vector<double>& base) {
  std::vector<std::vector<double>> t;
  for (double b : base) t.push_back({b * 1.002, b, b * 0.998, b * 1.001, b * 0.999});
  return t;
}

double zeroClock() { return 0.0; }

}  // namespace

TEST(LaunchTuning, ShapeNamesRoundTripAndBadNamesAreRejected) {
  std::vector<ForceShape> all = candidates();
  ForceShape odd;
  odd.bounds = 0;
  odd.block = 256;
  odd.blocks_per_sm = 2;
  odd.carveout = 50;
  all.push_back(odd);
  for (const ForceShape& s : all) {
    ForceShape back;
    back.bounds = 6;  // something else: parse must overwrite it
    ASSERT_TRUE(parseShapeName(s.name(), back)) << s.name();
    EXPECT_EQ(back, s) << s.name();
    EXPECT_EQ(back.name(), s.name());
  }
  EXPECT_EQ(odd.name(), "b256g2c50");
  odd.readonly = true;
  EXPECT_EQ(odd.name(), "b256g2c50r");
  ForceShape back;
  ASSERT_TRUE(parseShapeName("b256g2c50r", back));
  EXPECT_EQ(back, odd);
  // the read-only loads change the kernel, so the shape: lb4r is not lb4
  ForceShape lb4, lb4r;
  ASSERT_TRUE(parseShapeName("lb4", lb4));
  ASSERT_TRUE(parseShapeName("lb4r", lb4r));
  EXPECT_NE(lb4, lb4r);
  EXPECT_TRUE(lb4r.readonly);
  // so do the prefetches, and their level: lb4rp1 is neither lb4r nor lb4rp2
  ForceShape lb4rp1, lb4rp2;
  ASSERT_TRUE(parseShapeName("lb4rp1", lb4rp1));
  ASSERT_TRUE(parseShapeName("lb4rp2", lb4rp2));
  EXPECT_EQ(lb4rp1.prefetch, 1);
  EXPECT_TRUE(lb4rp1.readonly);
  EXPECT_NE(lb4rp1, lb4r);
  EXPECT_NE(lb4rp1, lb4rp2);
  ForceShape lb4rp4;
  ASSERT_TRUE(parseShapeName("lb4rp4", lb4rp4));
  EXPECT_EQ(lb4rp4.prefetch, 4);
  EXPECT_NE(lb4rp4, lb4rp2);
  // the shared bond copies are a final "o" on any shape: lb4rp3o is not lb4rp3
  for (const char* n : {"lb4o", "lb4so", "lb4ro", "lb4rp3o", "b128rp4o", "b256g2c50ro"}) {
    ForceShape o;
    ASSERT_TRUE(parseShapeName(n, o)) << n;
    EXPECT_TRUE(o.once) << n;
    EXPECT_EQ(o.name(), n);
    ForceShape plain;
    ASSERT_TRUE(parseShapeName(std::string(n).substr(0, std::string(n).size() - 1), plain));
    EXPECT_FALSE(plain.once);
    EXPECT_NE(o, plain) << n;
  }
  // "lb4sr": no split variant of the read-only loads; "r" alone is no shape;
  // a prefetch only after the "r" ("lb4p1"), of kind 1 to 4
  for (const char* bad :
       {"",       "lb",      "lb7",       "lb4x",       "lb44",   "b",      "b100",   "b2048",
        "b128g2", "b128g2c", "b128g99c0", "b128g0c101", "x128",   "lb4 ",   "lb4sr",  "r",
        "lbr",    "lb4rr",   "b128rr",    "lb4p1",      "lb4rp5", "lb4rp0", "lb5rp3", "lb6rp4",
        "lb4rp",  "lb4srp1", "rp1",       "lb4rp1p1",   "b128p2", "o",      "lbo",    "lb4oo",
        "lb4or",  "lb4op3",  "lb4rop3",   "ro"}) {
    ForceShape s;
    EXPECT_FALSE(parseShapeName(bad, s)) << "\"" << bad << "\" parsed as " << s.name();
  }
}

TEST(LaunchTuning, CandidatesStartWithTheDefaultAndAreDistinct) {
  const std::vector<ForceShape> c = candidates();
  ASSERT_GE(c.size(), 2u);
  EXPECT_EQ(c.front(), defaultShape());
  EXPECT_EQ(defaultShape().name(), "lb4");  // docs/benchmarks.md, run 4: the fastest on the H100
  for (size_t a = 0; a < c.size(); ++a)
    for (size_t b = a + 1; b < c.size(); ++b) EXPECT_NE(c[a], c[b]) << c[a].name();
}

TEST(LaunchTuning, KnobsDefaultsAndExplicitShapes) {
  const Knobs d = readKnobs(fakeEnv({{"HOME", "/home/x"}}));
  EXPECT_TRUE(d.tune);
  EXPECT_FALSE(d.shape_knobs);
  EXPECT_FALSE(d.fmad);
  EXPECT_FALSE(d.profile);
  EXPECT_EQ(d.shape, defaultShape());
  EXPECT_EQ(d.cache_path, "/home/x/.cache/icedem/gpu_tuning.json");

  const Knobs plain = readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_BOUNDS", "0"},
                                         {"ICEDEM_GPU_FORCE_BLOCK", "256"},
                                         {"ICEDEM_GPU_FORCE_BLOCKS_PER_SM", "2"},
                                         {"ICEDEM_GPU_FORCE_CARVEOUT", "50"}}));
  EXPECT_TRUE(plain.shape_knobs);
  EXPECT_EQ(plain.shape_knob, "ICEDEM_GPU_FORCE_BOUNDS");
  EXPECT_EQ(plain.shape.name(), "b256g2c50");

  const Knobs split = readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_SPLIT", "1"}}));
  EXPECT_TRUE(split.shape_knobs);
  EXPECT_EQ(split.shape.name(), "lb4s");
  const Knobs readonly = readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_READONLY", "1"}}));
  EXPECT_TRUE(readonly.shape_knobs);
  EXPECT_EQ(readonly.shape_knob, "ICEDEM_GPU_FORCE_READONLY");
  EXPECT_EQ(readonly.shape.name(), "lb4r");
  EXPECT_EQ(
      readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_BOUNDS", "0"}, {"ICEDEM_GPU_FORCE_READONLY", "1"}}))
          .shape.name(),
      "b128r");
  const Knobs prefetch =
      readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_READONLY", "1"}, {"ICEDEM_GPU_FORCE_PREFETCH", "2"}}));
  EXPECT_TRUE(prefetch.shape_knobs);
  EXPECT_EQ(prefetch.shape.name(), "lb4rp2");
  EXPECT_EQ(readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_PREFETCH", "0"}})).shape, defaultShape());
  const Knobs once = readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_READONLY", "1"},
                                        {"ICEDEM_GPU_FORCE_PREFETCH", "3"},
                                        {"ICEDEM_GPU_FORCE_BOND_ONCE", "1"}}));
  EXPECT_TRUE(once.shape_knobs);
  EXPECT_EQ(once.shape.name(), "lb4rp3o");
  EXPECT_EQ(readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_BOND_ONCE", "1"}})).shape_knob,
            "ICEDEM_GPU_FORCE_BOND_ONCE");
  // An explicit value equal to the default is still explicit (tools/gpu-check.sh
  // sets ICEDEM_GPU_FORCE_SPLIT=0 for its unsplit shapes): no tuning.
  const Knobs zero = readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_SPLIT", "0"}}));
  EXPECT_TRUE(zero.shape_knobs);
  EXPECT_EQ(zero.shape, defaultShape());
  // VAR= (empty) is unset.
  EXPECT_FALSE(readKnobs(fakeEnv({{"ICEDEM_GPU_FORCE_BOUNDS", ""}})).shape_knobs);

  EXPECT_FALSE(readKnobs(fakeEnv({{"ICEDEM_GPU_TUNE", "0"}})).tune);
  EXPECT_TRUE(readKnobs(fakeEnv({{"ICEDEM_GPU_FMAD", "1"}})).fmad);
  EXPECT_TRUE(readKnobs(fakeEnv({{"ICEDEM_GPU_PROFILE", "1"}})).profile);
}

TEST(LaunchTuning, BadKnobsNameTheVariableTheValueAndTheChoices) {
  struct Case {
    std::map<std::string, std::string> env;
    std::vector<std::string> says;
  };
  const Case cases[] = {
      {{{"ICEDEM_GPU_FORCE_BOUNDS", "7"}}, {"ICEDEM_GPU_FORCE_BOUNDS", "\"7\"", "4, 5, 6"}},
      {{{"ICEDEM_GPU_FORCE_SPLIT", "yes"}}, {"ICEDEM_GPU_FORCE_SPLIT", "\"yes\"", "0 or 1"}},
      {{{"ICEDEM_GPU_FORCE_BOUNDS", "0"}, {"ICEDEM_GPU_FORCE_SPLIT", "1"}},
       {"ICEDEM_GPU_FORCE_SPLIT", "ICEDEM_GPU_FORCE_BOUNDS to 4, 5"}},
      {{{"ICEDEM_GPU_FORCE_READONLY", "2"}}, {"ICEDEM_GPU_FORCE_READONLY", "\"2\"", "0 or 1"}},
      {{{"ICEDEM_GPU_FORCE_SPLIT", "1"}, {"ICEDEM_GPU_FORCE_READONLY", "1"}},
       {"ICEDEM_GPU_FORCE_READONLY", "no split variant", "unset ICEDEM_GPU_FORCE_SPLIT"}},
      {{{"ICEDEM_GPU_FORCE_READONLY", "1"}, {"ICEDEM_GPU_FORCE_PREFETCH", "5"}},
       {"ICEDEM_GPU_FORCE_PREFETCH", "\"5\"", "3 or 4 (its state alone"}},
      {{{"ICEDEM_GPU_FORCE_PREFETCH", "1"}},
       {"ICEDEM_GPU_FORCE_PREFETCH", "\"1\"", "ICEDEM_GPU_FORCE_READONLY=1"}},
      {{{"ICEDEM_GPU_FORCE_BOUNDS", "5"},
        {"ICEDEM_GPU_FORCE_READONLY", "1"},
        {"ICEDEM_GPU_FORCE_PREFETCH", "3"}},
       {"ICEDEM_GPU_FORCE_PREFETCH", "\"3\"", "BOUNDS 0 or 4 only"}},
      {{{"ICEDEM_GPU_FORCE_BOND_ONCE", "yes"}},
       {"ICEDEM_GPU_FORCE_BOND_ONCE", "\"yes\"", "0 or 1", "double buffer"}},
      {{{"ICEDEM_GPU_FORCE_BLOCK", "256"}}, {"ICEDEM_GPU_FORCE_BLOCK", "\"256\"", "BOUNDS=0"}},
      {{{"ICEDEM_GPU_FORCE_BOUNDS", "0"}, {"ICEDEM_GPU_FORCE_BLOCK", "100"}},
       {"ICEDEM_GPU_FORCE_BLOCK", "\"100\"", "multiple of 32"}},
      {{{"ICEDEM_GPU_FORCE_BOUNDS", "0"}, {"ICEDEM_GPU_FORCE_BLOCKS_PER_SM", "2x"}},
       {"ICEDEM_GPU_FORCE_BLOCKS_PER_SM", "\"2x\"", "0 (one thread per particle) to 64"}},
      {{{"ICEDEM_GPU_FORCE_BOUNDS", "0"}, {"ICEDEM_GPU_FORCE_CARVEOUT", "101"}},
       {"ICEDEM_GPU_FORCE_CARVEOUT", "\"101\"", "-1 (the driver's) to 100"}},
      {{{"ICEDEM_GPU_TUNE", "on"}}, {"ICEDEM_GPU_TUNE", "\"on\"", "0 or 1"}},
      {{{"ICEDEM_GPU_FMAD", "2"}}, {"ICEDEM_GPU_FMAD", "\"2\"", "0 or 1"}},
      {{{"ICEDEM_GPU_PROFILE", "true"}}, {"ICEDEM_GPU_PROFILE", "\"true\"", "0 or 1"}},
  };
  for (const Case& c : cases) {
    const std::string e = knobError(c.env);
    ASSERT_FALSE(e.empty()) << "no error for " << c.env.begin()->first;
    for (const std::string& s : c.says) EXPECT_NE(e.find(s), std::string::npos) << e;
  }
}

TEST(LaunchTuning, CachePathPrecedence) {
  EXPECT_EQ(
      cachePath(fakeEnv(
          {{"ICEDEM_GPU_TUNE_CACHE", "/a/t.json"}, {"XDG_CACHE_HOME", "/x"}, {"HOME", "/h"}})),
      "/a/t.json");
  EXPECT_EQ(cachePath(fakeEnv({{"XDG_CACHE_HOME", "/x"}, {"HOME", "/h"}})),
            "/x/icedem/gpu_tuning.json");
  EXPECT_EQ(cachePath(fakeEnv({{"HOME", "/h"}})), "/h/.cache/icedem/gpu_tuning.json");
  EXPECT_EQ(cachePath(fakeEnv({})), "");
  EXPECT_EQ(cachePath(fakeEnv({{"ICEDEM_GPU_TUNE_CACHE", "none"}, {"HOME", "/h"}})), "");
}

TEST(LaunchTuning, SizeBucketsArePowersOfTwo) {
  EXPECT_EQ(sizeBucket(0), 0);
  EXPECT_EQ(sizeBucket(1), 0);
  EXPECT_EQ(sizeBucket(2), 1);
  EXPECT_EQ(sizeBucket(3), 1);
  EXPECT_EQ(sizeBucket(524287), 18);
  EXPECT_EQ(sizeBucket(524288), 19);
  EXPECT_EQ(sizeBucket(594000), 19);  // Bohai
  EXPECT_EQ(sizeBucket(222453), 17);  // the wind turbine case
}

TEST(LaunchTuning, TheFastestMedianWinsBeyondTheMargin) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 2.0, 3.0}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
  // One outlier launch (a context switch) does not move a median of 5.
  EXPECT_EQ(selectFastest({{1.34, 1.33, 9.0, 1.34, 1.35}, {1.39, 1.38, 1.39, 1.40, 1.39}}), 0);
  // The H100's run-4 times (ms/step, docs/benchmarks.md): lb4 wins.
  EXPECT_EQ(selectFastest(fakeTimes({1.34, 1.39, 1.35, 1.45, 1.50, 1.51})), 0);
  // Another GPU where the split with 6 blocks is 10 % faster: it is taken.
  EXPECT_EQ(selectFastest(fakeTimes({1.34, 1.39, 1.35, 1.45, 1.206, 1.51})), 4);
  // 0.5 % faster is noise under the 1 % margin: the earlier one stays ...
  EXPECT_EQ(selectFastest(fakeTimes({1.34, 1.3333})), 0);
  // ... 2 % faster is not.
  EXPECT_EQ(selectFastest(fakeTimes({1.34, 1.313})), 1);
  EXPECT_EQ(selectFastest(fakeTimes({1.34, 1.3333}), 0.0), 1);
  // Candidates without a time, or with a broken one, are skipped.
  EXPECT_EQ(selectFastest({{}, {2.0}, {NAN}, {0.0}}), 1);
  EXPECT_EQ(selectFastest({{}, {}}), -1);
  EXPECT_EQ(selectFastest({}), -1);
}

TEST(LaunchTuning, CacheKeyNamesEverythingTheChoiceDependsOn) {
  const CacheKey k = someKey();
  const std::string t = k.text();
  for (const char* s : {"NVIDIA H100 80GB HBM3", "sm_90", "132 SMs", "2^19", "exact", "(test)"})
    EXPECT_NE(t.find(s), std::string::npos) << t;
  const std::string id = buildId();
  EXPECT_NE(id.find(ICEDEM_VERSION), std::string::npos) << id;
  EXPECT_EQ(id, buildId());  // stable within a run
}

TEST(LaunchTuning, CacheFileRoundTripKeysAndDamage) {
  const fs::path dir = freshDir("cache");
  const std::string path = (dir / "sub" / "gpu_tuning.json").string();
  const CacheKey k = someKey();
  CacheEntry e, got;
  std::string w;
  EXPECT_FALSE(readCache(path, k, got, w));  // no file yet: a miss, not a warning
  EXPECT_EQ(w, "");
  e.shape = "lb5s";
  e.medians_ms = {{"lb4", 1.34}, {"lb5s", 1.2}};
  ASSERT_TRUE(writeCache(path, k, e, w)) << w;  // creates the folders
  ASSERT_TRUE(readCache(path, k, got, w)) << w;
  EXPECT_EQ(got.shape, "lb5s");
  ASSERT_EQ(got.medians_ms.size(), 2u);
  EXPECT_EQ(got.medians_ms[1].first, "lb5s");
  EXPECT_DOUBLE_EQ(got.medians_ms[1].second, 1.2);
  // Any part of the key differing is a miss.
  CacheKey other = k;
  other.size_bucket = 17;
  EXPECT_FALSE(readCache(path, other, got, w));
  other = k;
  other.device = "NVIDIA H200";
  EXPECT_FALSE(readCache(path, other, got, w));
  other = k;
  other.build = "icedem 0.1.0 (other)";
  EXPECT_FALSE(readCache(path, other, got, w));
  // A second key joins the first.
  other = k;
  other.size_bucket = 17;
  CacheEntry e2{"b128", {{"b128", 0.5}}};
  ASSERT_TRUE(writeCache(path, other, e2, w)) << w;
  ASSERT_TRUE(readCache(path, k, got, w));
  EXPECT_EQ(got.shape, "lb5s");
  ASSERT_TRUE(readCache(path, other, got, w));
  EXPECT_EQ(got.shape, "b128");
  // A damaged file: a miss with a warning, and the next write replaces it.
  std::ofstream(path, std::ios::trunc) << "{\"format\": 1, \"entries\": {";
  EXPECT_FALSE(readCache(path, k, got, w));
  EXPECT_NE(w.find("damaged"), std::string::npos) << w;
  ASSERT_TRUE(writeCache(path, k, e, w)) << w;
  ASSERT_TRUE(readCache(path, k, got, w)) << w;
  EXPECT_EQ(got.shape, "lb5s");
  // An entry naming a shape this build does not know: a miss with a warning.
  std::ofstream(path, std::ios::trunc) << "{\"format\": 1, \"entries\": {\"" << k.text()
                                       << "\": {\"shape\": \"lb9\", \"medians_ms\": []}}}";
  EXPECT_FALSE(readCache(path, k, got, w));
  EXPECT_NE(w.find("lb9"), std::string::npos) << w;
  // An unwritable place: false and a warning, never an exception.
  EXPECT_FALSE(writeCache("/proc/icedem_no/gpu_tuning.json", k, e, w));
  EXPECT_NE(w.find("cannot write"), std::string::npos) << w;
  fs::remove_all(dir);
}

TEST(LaunchTuning, PrecedenceKnobsThenOffThenCacheThenMeasurement) {
  const fs::path dir = freshDir("decide");
  const std::string cache = (dir / "gpu_tuning.json").string();
  const CacheKey key = someKey();
  int calls = 0;
  // lb4 lb5 lb4s lb5s lb6s b128 lb4r b128r lb4rp3 lb4rp4 b128rp4: lb6s fastest
  const std::vector<double> lb6s_fastest = {1.34, 1.39, 1.35, 1.45, 1.206, 1.51,
                                            1.33, 1.50, 1.32, 1.30, 1.48};
  std::vector<double> base = lb6s_fastest;
  const Measure measure = [&](const std::vector<ForceShape>& shapes) {
    ++calls;
    EXPECT_EQ(shapes.size(), base.size());
    return fakeTimes(base);
  };
  const std::map<std::string, std::string> cache_env = {{"ICEDEM_GPU_TUNE_CACHE", cache}};

  // 1. An explicit knob: its shape, nothing measured, the tuner's switch ignored.
  auto env = cache_env;
  env["ICEDEM_GPU_FORCE_BOUNDS"] = "5";
  env["ICEDEM_GPU_TUNE"] = "1";
  Decision d = decide(readKnobs(fakeEnv(env)), key, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Knobs);
  EXPECT_EQ(d.shape.name(), "lb5");
  EXPECT_EQ(calls, 0);
  EXPECT_NE(describe(d).find("ICEDEM_GPU_FORCE_BOUNDS"), std::string::npos) << describe(d);

  // 2. Tuning off: the default.
  env = cache_env;
  env["ICEDEM_GPU_TUNE"] = "0";
  d = decide(readKnobs(fakeEnv(env)), key, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Off);
  EXPECT_EQ(d.shape, defaultShape());
  EXPECT_EQ(calls, 0);

  // 4. No cache entry: measured, the fastest taken and cached.
  const Knobs on = readKnobs(fakeEnv(cache_env));
  d = decide(on, key, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Measured);
  EXPECT_EQ(d.shape.name(), "lb6s");
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(d.medians_ms.size(), base.size());
  EXPECT_DOUBLE_EQ(d.medians_ms[4].second, 1.206);
  const std::string line = describe(d);
  for (const char* s : {"lb6s", "measured", "lb4 1.340 ms", "cached in"})
    EXPECT_NE(line.find(s), std::string::npos) << line;

  // 3. A second run: the cache's choice, nothing measured, even where the
  // times would now say otherwise.
  base.assign(base.size(), 2.0);
  base[0] = 1.0;
  d = decide(on, key, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Cache);
  EXPECT_EQ(d.shape.name(), "lb6s");
  EXPECT_EQ(calls, 1);
  EXPECT_NE(describe(d).find("from the cache"), std::string::npos) << describe(d);

  // Another case size: measured again.
  CacheKey small = key;
  small.size_bucket = 10;
  d = decide(on, small, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Measured);
  EXPECT_EQ(d.shape.name(), "lb4");
  EXPECT_EQ(calls, 2);

  // Nothing to measure (a rank without particles): the default, not cached.
  CacheKey empty = key;
  empty.size_bucket = 0;
  d = decide(
      on, empty, [](const std::vector<ForceShape>&) { return std::vector<std::vector<double>>(); },
      zeroClock);
  EXPECT_EQ(d.source, Source::Default);
  EXPECT_EQ(d.shape, defaultShape());
  CacheEntry got;
  std::string w;
  EXPECT_FALSE(readCache(cache, empty, got, w));

  // A damaged cache: measured, rewritten, and the line says why.
  std::ofstream(cache, std::ios::trunc) << "not json";
  d = decide(on, key, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Measured);
  EXPECT_EQ(calls, 3);
  EXPECT_NE(describe(d).find("damaged"), std::string::npos) << describe(d);
  EXPECT_TRUE(readCache(cache, key, got, w)) << w;

  // No cache at all: measured every time.
  const Knobs none = readKnobs(fakeEnv({{"ICEDEM_GPU_TUNE_CACHE", "none"}}));
  base = lb6s_fastest;
  decide(none, key, measure, zeroClock);
  d = decide(none, key, measure, zeroClock);
  EXPECT_EQ(d.source, Source::Measured);
  EXPECT_EQ(calls, 5);
  fs::remove_all(dir);
}
