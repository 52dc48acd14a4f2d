// The host half of the force kernel's launch tuner (launch_tuning.hpp).
#include "icedem/launch_tuning.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "icedem/config.hpp"

#ifndef ICEDEM_GIT_COMMIT
#define ICEDEM_GIT_COMMIT "unknown"
#endif

namespace icedem {
namespace launch_tuning {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ForceShape::name() const {
  const std::string r = std::string(readonly ? "r" : "") +
                        (prefetch > 0 ? "p" + std::to_string(prefetch) : "") + (once ? "o" : "");
  if (bounds > 0) return "lb" + std::to_string(bounds) + (split ? "s" : "") + r;
  std::string n = "b" + std::to_string(block);
  if (blocks_per_sm != 0 || carveout != -1)
    n += "g" + std::to_string(blocks_per_sm) + "c" + std::to_string(carveout);
  return n + r;
}

bool ForceShape::operator==(const ForceShape& o) const {
  if (bounds != o.bounds || readonly != o.readonly || prefetch != o.prefetch || once != o.once)
    return false;
  if (bounds > 0) return split == o.split;
  return block == o.block && blocks_per_sm == o.blocks_per_sm && carveout == o.carveout;
}

namespace {

/// A whole decimal integer, nothing else; false otherwise.
bool parseInt(const std::string& s, int& out) {
  if (s.empty() || s.size() > 9) return false;
  size_t i = s[0] == '-' ? 1 : 0;
  if (i == s.size()) return false;
  for (size_t k = i; k < s.size(); ++k)
    if (s[k] < '0' || s[k] > '9') return false;
  out = std::stoi(s);
  return true;
}

bool validBlock(int b) { return b >= 32 && b <= 1024 && b % 32 == 0; }

}  // namespace

bool parseShapeName(const std::string& whole, ForceShape& out) {
  ForceShape s;
  // a final "o": the bond copies shared (kernels/bond_copies.hpp)
  std::string name = whole;
  s.once = name.size() > 1 && name.back() == 'o';
  if (s.once) name.pop_back();
  // a final "p1" to "p4" after the "r": the prefetch kind ("lb4p1" is no name)
  if (name.size() > 2 && name[name.size() - 2] == 'p' && name.back() >= '1' && name.back() <= '4') {
    s.prefetch = name.back() - '0';
    name.resize(name.size() - 2);
    if (name.empty() || name.back() != 'r') return false;
  }
  // a final "r": the read-only loads (not with a split body: "lb4sr" is no name)
  s.readonly = !name.empty() && name.back() == 'r';
  if (s.readonly) name.pop_back();
  if (name.rfind("lb", 0) == 0) {
    std::string b = name.substr(2);
    s.split = !b.empty() && b.back() == 's';
    if (s.split && s.readonly) return false;
    if (s.split) b.pop_back();
    if (b != "4" && b != "5" && b != "6") return false;
    s.bounds = b[0] - '0';
    if (s.prefetch > 0 && s.bounds != 4) return false;  // built for bounds 4 only
    out = s;
    return true;
  }
  if (name.rfind("b", 0) != 0) return false;
  s.bounds = 0;
  const std::string rest = name.substr(1);
  const size_t g = rest.find('g');
  int block = 0;
  if (g == std::string::npos) {
    if (!parseInt(rest, block) || !validBlock(block)) return false;
    s.block = block;
    out = s;
    return true;
  }
  const size_t c = rest.find('c', g);
  int per_sm = 0, carve = 0;
  if (c == std::string::npos || !parseInt(rest.substr(0, g), block) || !validBlock(block) ||
      !parseInt(rest.substr(g + 1, c - g - 1), per_sm) || per_sm < 0 || per_sm > 64 ||
      !parseInt(rest.substr(c + 1), carve) || carve < -1 || carve > 100)
    return false;
  s.block = block;
  s.blocks_per_sm = per_sm;
  s.carveout = carve;
  out = s;
  return true;
}

// The launch without tuning (docs/benchmarks.md, run 4). With the
// slot-major layout every slot access is coalesced and the kernel is
// latency-bound: more resident warps pay, even at the price of spills.
// Measured on an H100 (Bohai, 2026-12-15): lb4 (at most 128 registers a
// thread, 16 warps per SM) 1.33 ms; b128 (no bounds: 162 registers, 12
// warps) 1.50 ms; 192 threads and one block per SM (the best of the
// particle-major layout) 2.54 ms.
ForceShape defaultShape() { return ForceShape{}; }

std::vector<ForceShape> candidates() {
  std::vector<ForceShape> c;
  // lb4r, b128r: the two fastest of the H100 and H200 (lb4, b128) with the
  // read-only loads; lb4r is the Bohai case's best on both (docs/benchmarks.md
  // runs 9 and 10); at ~100k elements b128 won (runs 6-8, before b128r existed).
  // lb4rp3, lb4rp4, b128rp4: the same with the next bond's state prefetched
  // into L1 or L2, with lb4r's registers (runs 12 and 13 on an H200: lb4rp3
  // and lb4rp4 1.05x lb4r, the fastest; b128rp4 1.07x b128r). The partner
  // prefetch (lb4rp1, lb4rp2, b128rp2) ran behind them in three sittings and
  // is not timed (ICEDEM_GPU_FORCE_PREFETCH and tools/gpu-check.sh still
  // run it).
  // The shapes with shared bond copies ("lb4rp3o", kernels/bond_copies.hpp)
  // are not candidates yet: built and tested on the emulated GPU only, they
  // join the list once gpu_tests_bond_once has passed on a GPU and the
  // sweep has timed them (ICEDEM_GPU_FORCE_BOND_ONCE and tools/gpu-check.sh
  // run them).
  for (const char* n : {"lb4", "lb5", "lb4s", "lb5s", "lb6s", "b128", "lb4r", "b128r", "lb4rp3",
                        "lb4rp4", "b128rp4"}) {
    ForceShape s;
    parseShapeName(n, s);
    c.push_back(s);
  }
  return c;
}

namespace {

const char* envValue(const Environment& env, const char* name) {
  const char* v = env(name);
  return v && *v ? v : nullptr;  // VAR= (empty) counts as unset
}

/// The process environment as an Environment.
const char* processEnvironment(const char* name) { return std::getenv(name); }

int integer(const Environment& env, const char* name, int lo, int hi, const std::string& what,
            bool (*ok)(int) = nullptr) {
  const std::string s = envValue(env, name);
  int k = 0;
  if (!parseInt(s, k) || k < lo || k > hi || (ok && !ok(k)))
    throw ConfigError(name, "\"" + s + "\"", what + "; unset it for the default");
  return k;
}

}  // namespace

Knobs readKnobs(const Environment& env) {
  Knobs k;
  k.fmad =
      environmentFlag(env, "ICEDEM_GPU_FMAD", false, "1: physics kernels with FMA contraction");
  k.profile = environmentFlag(env, "ICEDEM_GPU_PROFILE", false, "1: per-method wall times at exit");
  k.tune =
      environmentFlag(env, "ICEDEM_GPU_TUNE", true,
                      "1: the force kernel's launch measured at start-up, 0: the default launch");
  k.cache_path = cachePath(env);

  ForceShape s = defaultShape();
  const char* const shape_vars[] = {"ICEDEM_GPU_FORCE_BOUNDS",        "ICEDEM_GPU_FORCE_SPLIT",
                                    "ICEDEM_GPU_FORCE_READONLY",      "ICEDEM_GPU_FORCE_PREFETCH",
                                    "ICEDEM_GPU_FORCE_BOND_ONCE",     "ICEDEM_GPU_FORCE_BLOCK",
                                    "ICEDEM_GPU_FORCE_BLOCKS_PER_SM", "ICEDEM_GPU_FORCE_CARVEOUT"};
  for (const char* v : shape_vars)
    if (envValue(env, v) && !k.shape_knobs) {
      k.shape_knobs = true;
      k.shape_knob = v;
    }
  if (envValue(env, "ICEDEM_GPU_FORCE_BOUNDS")) {
    const std::string b = envValue(env, "ICEDEM_GPU_FORCE_BOUNDS");
    if (b != "0" && b != "4" && b != "5" && b != "6")
      throw ConfigError("ICEDEM_GPU_FORCE_BOUNDS", "\"" + b + "\"",
                        "must be 0 (no launch bounds) or 4, 5, 6 (resident blocks of 128 threads "
                        "per multiprocessor); unset it for the default (4)");
    s.bounds = b[0] - '0';
  }
  s.split =
      environmentFlag(env, "ICEDEM_GPU_FORCE_SPLIT", false,
                      "1: the force body as two kernels, with ICEDEM_GPU_FORCE_BOUNDS 4, 5 or 6");
  if (s.split && s.bounds == 0)
    throw ConfigError("ICEDEM_GPU_FORCE_SPLIT", "\"1\"",
                      "the split kernels have launch bounds: set ICEDEM_GPU_FORCE_BOUNDS to 4, 5 "
                      "or 6, or unset ICEDEM_GPU_FORCE_SPLIT");
  s.readonly = environmentFlag(env, "ICEDEM_GPU_FORCE_READONLY", false,
                               "1: the force body's read-only arrays through ld.global.nc");
  if (s.readonly && s.split)
    throw ConfigError("ICEDEM_GPU_FORCE_READONLY", "\"1\"",
                      "the read-only loads have no split variant: unset ICEDEM_GPU_FORCE_SPLIT "
                      "or ICEDEM_GPU_FORCE_READONLY");
  if (const char* pf = envValue(env, "ICEDEM_GPU_FORCE_PREFETCH")) {
    const std::string v = pf;
    if (v.size() != 1 || v[0] < '0' || v[0] > '4')
      throw ConfigError("ICEDEM_GPU_FORCE_PREFETCH", "\"" + v + "\"",
                        "must be 0 (none), 1 or 2 (the next bond's partner and state into L1 or "
                        "L2), 3 or 4 (its state alone into L1 or L2); unset it for the default "
                        "(0)");
    s.prefetch = v[0] - '0';
    if (s.prefetch > 0 && s.bounds != 0 && s.bounds != 4)
      throw ConfigError("ICEDEM_GPU_FORCE_PREFETCH", "\"" + v + "\"",
                        "the prefetching kernels are built with ICEDEM_GPU_FORCE_BOUNDS 0 or 4 "
                        "only: set one of those, or unset ICEDEM_GPU_FORCE_PREFETCH");
    if (s.prefetch > 0 && !s.readonly)
      throw ConfigError("ICEDEM_GPU_FORCE_PREFETCH", "\"" + v + "\"",
                        "the prefetch comes with the read-only loads: set "
                        "ICEDEM_GPU_FORCE_READONLY=1, or unset ICEDEM_GPU_FORCE_PREFETCH");
  }
  s.once = environmentFlag(env, "ICEDEM_GPU_FORCE_BOND_ONCE", false,
                           "1: each bond's two state copies shared as a double buffer, the "
                           "updated state stored by one end (kernels/bond_copies.hpp)");
  // The shape without bounds: meaningless with bounds, so an error there
  // rather than a knob that silently does nothing.
  struct Plain {
    const char* name;
    int lo, hi;
    const char* what;
    bool (*ok)(int);
    int ForceShape::*field;
  };
  const Plain plain[] = {
      {"ICEDEM_GPU_FORCE_BLOCK", 32, 1024, "must be a multiple of 32 from 32 to 1024 (threads)",
       validBlock, &ForceShape::block},
      {"ICEDEM_GPU_FORCE_BLOCKS_PER_SM", 0, 64,
       "must be 0 (one thread per particle) to 64 (blocks per multiprocessor)", nullptr,
       &ForceShape::blocks_per_sm},
      {"ICEDEM_GPU_FORCE_CARVEOUT", -1, 100,
       "must be -1 (the driver's) to 100 (shared-memory carveout in percent)", nullptr,
       &ForceShape::carveout}};
  for (const Plain& p : plain) {
    if (!envValue(env, p.name)) continue;
    if (s.bounds != 0)
      throw ConfigError(p.name, "\"" + std::string(envValue(env, p.name)) + "\"",
                        "applies only without launch bounds: set ICEDEM_GPU_FORCE_BOUNDS=0, or "
                        "unset " +
                            std::string(p.name));
    s.*p.field = integer(env, p.name, p.lo, p.hi, p.what, p.ok);
  }
  k.shape = s;
  return k;
}

bool environmentFlag(const Environment& env, const char* name, bool fallback,
                     const std::string& what) {
  const char* v = envValue(env, name);
  if (!v) return fallback;
  const std::string s = v;
  if (s == "0") return false;
  if (s == "1") return true;
  throw ConfigError(name, "\"" + s + "\"",
                    "must be 0 or 1 (" + what + "); unset it for the default");
}

bool environmentFlag(const char* name, bool fallback, const std::string& what) {
  return environmentFlag(processEnvironment, name, fallback, what);
}

Knobs readKnobs() { return readKnobs(processEnvironment); }

std::string cachePath(const Environment& env) {
  if (const char* p = envValue(env, "ICEDEM_GPU_TUNE_CACHE"))
    return std::string(p) == "none" ? std::string() : std::string(p);
  if (const char* x = envValue(env, "XDG_CACHE_HOME"))
    return std::string(x) + "/icedem/gpu_tuning.json";
  if (const char* h = envValue(env, "HOME"))
    return std::string(h) + "/.cache/icedem/gpu_tuning.json";
  return std::string();
}

int sizeBucket(int64_t particles) {
  int b = 0;
  while (particles >= 2) {
    particles >>= 1;
    ++b;
  }
  return b;
}

std::string CacheKey::text() const {
  std::ostringstream o;
  o << device << " | sm_" << cc_major << cc_minor << " | " << multiprocessors << " SMs | 2^"
    << size_bucket << " particles | " << arithmetic << " | " << build;
  return o.str();
}

std::string buildId() {
  std::string id = std::string("icedem ") + ICEDEM_VERSION + " (" + ICEDEM_GIT_COMMIT + ")";
  // A rebuild of the same commit (kernels edited, other flags) must measure
  // again: the executable's size and time stand for the build itself.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto size = fs::file_size(exe, ec);
    const auto time = fs::last_write_time(exe, ec);
    if (!ec)
      id += " exe " + std::to_string(size) + "/" +
            std::to_string(
                std::chrono::duration_cast<std::chrono::seconds>(time.time_since_epoch()).count());
  }
  return id;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int selectFastest(const std::vector<std::vector<double>>& times_ms, double margin) {
  int best = -1;
  double best_t = 0.0;
  for (size_t k = 0; k < times_ms.size(); ++k) {
    const double t = median(times_ms[k]);
    if (!(t > 0.0) || !std::isfinite(t)) continue;  // no time, or a broken one
    if (best < 0 || t < best_t * (1.0 - margin)) {
      best = static_cast<int>(k);
      best_t = t;
    }
  }
  return best;
}

namespace {

constexpr int kCacheFormat = 1;
constexpr size_t kCacheMaxEntries = 64;  ///< oldest dropped beyond (each rebuild adds one)

/// The file's JSON, or an empty cache; `warning` when it exists but is damaged.
json loadCacheFile(const std::string& path, std::string& warning) {
  json j = {{"format", kCacheFormat}, {"entries", json::object()}};
  std::ifstream in(path);
  if (!in) return j;
  try {
    json f = json::parse(in);
    if (f.is_object() && f.value("format", 0) == kCacheFormat && f.contains("entries") &&
        f["entries"].is_object())
      return f;
    warning = "the tuning cache " + path + " has another format: measuring again";
  } catch (const json::exception& e) {
    warning = "the tuning cache " + path + " is damaged (" + e.what() + "): measuring again";
  }
  return j;
}

}  // namespace

bool readCache(const std::string& path, const CacheKey& key, CacheEntry& out,
               std::string& warning) {
  warning.clear();
  if (path.empty()) return false;
  const json j = loadCacheFile(path, warning);
  const json& entries = j["entries"];
  const auto it = entries.find(key.text());
  if (it == entries.end()) return false;
  try {
    CacheEntry e;
    e.shape = it->at("shape").get<std::string>();
    ForceShape s;
    if (!parseShapeName(e.shape, s)) {
      warning = "the tuning cache " + path + " names an unknown shape \"" + e.shape +
                "\": measuring again";
      return false;
    }
    for (const json& m : it->at("medians_ms"))
      e.medians_ms.emplace_back(m.at(0).get<std::string>(), m.at(1).get<double>());
    out = e;
    return true;
  } catch (const json::exception& ex) {
    warning =
        "the tuning cache " + path + " has a damaged entry (" + ex.what() + "): measuring again";
    return false;
  }
}

bool writeCache(const std::string& path, const CacheKey& key, const CacheEntry& e,
                std::string& warning) {
  warning.clear();
  if (path.empty()) return false;
  std::string damaged;
  json j = loadCacheFile(path, damaged);
  json entry;
  entry["shape"] = e.shape;
  entry["medians_ms"] = json::array();
  for (const auto& m : e.medians_ms) entry["medians_ms"].push_back({m.first, m.second});
  entry["written"] = static_cast<long long>(std::chrono::duration_cast<std::chrono::seconds>(
                                                std::chrono::system_clock::now().time_since_epoch())
                                                .count());
  json& entries = j["entries"];
  entries[key.text()] = entry;
  while (entries.size() > kCacheMaxEntries) {
    auto oldest = entries.begin();
    for (auto it = entries.begin(); it != entries.end(); ++it)
      if (it->value("written", 0LL) < oldest->value("written", 0LL)) oldest = it;
    entries.erase(oldest);
  }
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  // Another rank of the node may write at the same time: each through its
  // own temporary file, then an atomic rename (the last one wins).
  const std::string tmp = path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << "\n";
    if (!out) {
      warning = "cannot write the tuning cache " + tmp + ": " + std::strerror(errno);
      fs::remove(tmp, ec);
      return false;
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    warning = "cannot write the tuning cache " + path + ": " + ec.message();
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

Decision decide(const Knobs& knobs, const CacheKey& key, const Measure& measure,
                const std::function<double()>& clock_s) {
  Decision d;
  if (knobs.shape_knobs) {
    d.source = Source::Knobs;
    d.shape = knobs.shape;
    d.note = knobs.shape_knob;
    return d;
  }
  if (!knobs.tune) {
    d.source = Source::Off;
    d.shape = defaultShape();
    return d;
  }
  std::string read_warning, warning;
  CacheEntry cached;
  if (readCache(knobs.cache_path, key, cached, read_warning)) {
    d.source = Source::Cache;
    parseShapeName(cached.shape, d.shape);
    d.medians_ms = cached.medians_ms;
    d.note = knobs.cache_path;
    return d;
  }
  const std::vector<ForceShape> cands = candidates();
  const double t0 = clock_s();
  const std::vector<std::vector<double>> times = measure(cands);
  d.seconds = clock_s() - t0;
  const int k = selectFastest(times);
  if (k < 0) {
    d.source = Source::Default;
    d.shape = defaultShape();
    d.note = "nothing to measure";
    if (!read_warning.empty()) d.note += "; " + read_warning;
    return d;
  }
  d.source = Source::Measured;
  d.shape = cands[static_cast<size_t>(k)];
  for (size_t c = 0; c < cands.size() && c < times.size(); ++c)
    if (!times[c].empty()) d.medians_ms.emplace_back(cands[c].name(), median(times[c]));
  if (knobs.cache_path.empty()) {
    d.note = "no cache (ICEDEM_GPU_TUNE_CACHE=none, or no HOME)";
  } else if (writeCache(knobs.cache_path, key, CacheEntry{d.shape.name(), d.medians_ms}, warning)) {
    d.note = "cached in " + knobs.cache_path;
  } else {
    d.note = warning;
  }
  // A damaged cache was replaced by this write: say so.
  if (!read_warning.empty()) d.note += "; " + read_warning;
  return d;
}

namespace {
std::string medians(const Decision& d) {
  std::string s;
  char buf[64];
  for (const auto& m : d.medians_ms) {
    std::snprintf(buf, sizeof buf, "%s%s %.3f ms", s.empty() ? "" : ", ", m.first.c_str(),
                  m.second);
    s += buf;
  }
  return s;
}
}  // namespace

std::string describe(const Decision& d) {
  const std::string n = d.shape.name();
  char buf[64];
  switch (d.source) {
    case Source::Knobs:
      return "gpu tuning: force kernel " + n + " from " + d.note +
             " (an ICEDEM_GPU_FORCE_* knob overrides the tuner)";
    case Source::Off:
      return "gpu tuning: off (ICEDEM_GPU_TUNE=0), force kernel " + n + " (the default)";
    case Source::Cache:
      return "gpu tuning: force kernel " + n + " from the cache " + d.note + " (" + medians(d) +
             ")";
    case Source::Measured:
      std::snprintf(buf, sizeof buf, "%.3f s", d.seconds);
      return "gpu tuning: force kernel " + n + ", measured in " + buf + " (median of " +
             std::to_string(kTimedLaunches) + " launches: " + medians(d) + "); " + d.note;
    case Source::Default:
      break;
  }
  return "gpu tuning: force kernel " + n + " (the default: " + d.note + ")";
}

}  // namespace launch_tuning
}  // namespace icedem
