#pragma once
/// \file launch_tuning.hpp
/// The CUDA force kernel's launch shape, chosen by measurement at start-up
/// (docs/gpu.md, "Launch shapes"): the host half of the tuner, plain C++ that
/// the CPU build compiles and tests/unit tests with fake timings. The CUDA
/// backend (cuda/gpu_autotune.cu) only times the candidates on the run's own
/// state and hands the times here.
///
/// What decides the shape, first match wins:
///  1. an explicit ICEDEM_GPU_FORCE_* knob (any of them set): the default
///     shape with the knobs' values, no measurement;
///  2. ICEDEM_GPU_TUNE=0: the default shape;
///  3. an entry of the cache for this device, build, arithmetic and case size;
///  4. the measurement: the fastest candidate, written to the cache.
/// Every shape computes each particle in one thread, alone, with the same
/// arithmetic: the choice changes the speed, never a result bit.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace icedem {
namespace launch_tuning {

/// One launch of the force kernel.
struct ForceShape {
  int bounds = 4;         ///< 4, 5, 6: __launch_bounds__(128, bounds); 0: none, the fields below
  bool split = false;     ///< bounds > 0: the bond and the contact half as two kernels
  int block = 128;        ///< bounds 0: threads per block
  int blocks_per_sm = 0;  ///< bounds 0: grid of at most this many blocks per SM (0: no cap)
  int carveout = -1;      ///< bounds 0: shared-memory carveout [%] (-1: the driver's)
  bool readonly = false;  ///< not with split: read-only arrays through ld.global.nc
  int prefetch = 0;       ///< with readonly, 1-4: the next bond's lines (PrefetchLoads)
  bool once = false;      ///< each bond's two copies shared, stored by one end (bond_copies.hpp)

  /// "lb4", "lb5s" (split), "b128" (no bounds, driver carveout, no grid cap),
  /// "b128g2c50" (2 blocks per SM, carveout 50 %), a final "r" for readonly
  /// ("lb4r", "b128r"), then "p1" to "p4" for prefetch ("lb4rp1", "b128rp2"),
  /// and a final "o" for once ("lb4o", "lb4rp3o"): the names of
  /// tools/gpu-check.sh's sweep.
  std::string name() const;
  bool operator==(const ForceShape& o) const;
  bool operator!=(const ForceShape& o) const { return !(*this == o); }
};

/// The inverse of name(); false (and `out` untouched) on a name that is not one.
bool parseShapeName(const std::string& name, ForceShape& out);

/// The shape without tuning, and the one the ICEDEM_GPU_FORCE_* knobs build
/// on: lb4, the fastest of run 4 (docs/benchmarks.md). lb4r has since been
/// faster on an H100 and an H200 (runs 9, 10), lb4rp3 on an H200 (runs
/// 12, 13): the tuner picks them; the default stays until an H100 has run
/// lb4rp3 (the knobs' defaults would change with it).
ForceShape defaultShape();
/// The candidates the tuner times, the default first: the contenders of the
/// H100 sweep (docs/benchmarks.md, run 4 and issue 17: lb4 4.10e8 particle-
/// steps/s, lb5 3.98e8, lb4s 4.06e8, b128 3.66e8), the split shapes whose
/// fewer registers may pay on another GPU (lb5s, lb6s), and the read-only
/// and state-prefetching shapes (launch_tuning.cpp says which). Shapes
/// measured far behind (lb6, 160/256 threads, grid caps, the partner
/// prefetch) are left out: start-up stays short.
std::vector<ForceShape> candidates();

/// The ICEDEM_GPU_* environment variables, validated. A bad value throws
/// ConfigError naming the variable, the value and the choices.
struct Knobs {
  bool fmad = false;         ///< ICEDEM_GPU_FMAD=1: FMA-contracted physics
  bool profile = false;      ///< ICEDEM_GPU_PROFILE=1
  bool tune = true;          ///< ICEDEM_GPU_TUNE (default 1)
  std::string cache_path;    ///< the tuner's cache file ("" : no cache)
  bool shape_knobs = false;  ///< any ICEDEM_GPU_FORCE_* set: the shape below, no tuning
  std::string shape_knob;    ///< the first of them set (for the message)
  ForceShape shape;          ///< defaultShape() with the knobs' values
};
/// getenv, or a fake environment in tests.
using Environment = std::function<const char*(const char*)>;
Knobs readKnobs(const Environment& env);
Knobs readKnobs();  ///< from the process environment
/// An on/off environment variable: unset or empty gives `fallback`, "0" and
/// "1" give false and true, anything else throws ConfigError naming the
/// variable, the value and `what` 1 means. (Also ICEDEM_GHOST_OVERLAP.)
bool environmentFlag(const Environment& env, const char* name, bool fallback,
                     const std::string& what);
bool environmentFlag(const char* name, bool fallback, const std::string& what);

/// The cache file: ICEDEM_GPU_TUNE_CACHE, else $XDG_CACHE_HOME/icedem/
/// gpu_tuning.json, else $HOME/.cache/icedem/gpu_tuning.json; "" when none
/// of them is set (no cache).
std::string cachePath(const Environment& env);

/// The case-size bucket: floor(log2(particles)) (0 for fewer than 2): shapes
/// tuned on 2^19 particles serve every run of 524,288 to 1,048,575.
int sizeBucket(int64_t particles);

/// What a cached choice is valid for.
struct CacheKey {
  std::string device;  ///< cudaDeviceProp::name
  int cc_major = 0, cc_minor = 0;
  int multiprocessors = 0;
  int size_bucket = 0;
  std::string arithmetic;  ///< the physics build ("exact (--fmad=false)", "fma")
  std::string build;       ///< icedem version and commit (buildId())
  std::string text() const;
};
/// "icedem VERSION (COMMIT)": the commit is the checkout's at configure time.
std::string buildId();

/// The median of each candidate's launch times [ms], and the chosen index:
/// the fastest median, where a candidate must beat every earlier one by more
/// than `margin` (relative) to be taken, so timing noise of a few tenths of
/// a percent keeps the list's order (the default first). -1 when there is
/// no candidate with a time.
double median(std::vector<double> v);
/// Launches a candidate gets: one untimed (module load, caches), then the
/// timed ones, each from the same state (cuda/gpu_autotune.cu).
constexpr int kWarmupLaunches = 1;
constexpr int kTimedLaunches = 5;
int selectFastest(const std::vector<std::vector<double>>& times_ms, double margin = 0.01);

/// A cached choice: the shape's name and the medians it was chosen from.
struct CacheEntry {
  std::string shape;
  std::vector<std::pair<std::string, double>> medians_ms;
};
/// The entry for `key` in the cache file at `path`; false when the file, the
/// entry or its shape name is missing or unreadable (a damaged file is not
/// an error: the tuner measures again and rewrites it; `warning` says why).
bool readCache(const std::string& path, const CacheKey& key, CacheEntry& out, std::string& warning);
/// Adds or replaces the entry (a new file through a rename, so a reader never
/// sees half a file); false and `warning` when it cannot be written.
bool writeCache(const std::string& path, const CacheKey& key, const CacheEntry& e,
                std::string& warning);

/// How the shape of a run was decided, for the one line printed at start.
enum class Source { Knobs, Off, Cache, Measured, Default };
struct Decision {
  Source source = Source::Default;
  ForceShape shape;
  std::vector<std::pair<std::string, double>> medians_ms;  ///< Measured, Cache
  double seconds = 0.0;                                    ///< the measurement's wall time
  std::string note;                                        ///< knob name, cache path, warning
};

/// The tuner's steps around the measurement: the backend passes a function
/// that times the candidates (their launch times [ms], in candidates() order;
/// an empty vector when it cannot measure, e.g. no particles). Applies the
/// precedence above, reads and writes the cache.
using Measure = std::function<std::vector<std::vector<double>>(const std::vector<ForceShape>&)>;
Decision decide(const Knobs& knobs, const CacheKey& key, const Measure& measure,
                const std::function<double()>& clock_s);
/// "gpu tuning: force kernel lb4 (measured in 0.21 s: lb4 1.312 ms, ...)".
std::string describe(const Decision& d);

}  // namespace launch_tuning
}  // namespace icedem
