/// \file input_limits.cpp
/// Refusals of what no single key's range catches (input_limits.hpp).
#include "icedem/input_limits.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "icedem/ice_feed.hpp"
#include "icedem/number_text.hpp"
#include "icedem/pair_lists.hpp"
#include "icedem/particle_store.hpp"

namespace icedem {
namespace {

/// Longest texts: the resolved configuration is one HDF5 attribute of the
/// history and of each checkpoint, and an attribute must fit a 64 KiB
/// object header; the numbers take ~4 KiB, the texts get the rest with room.
constexpr size_t kMaxNameBytes = 256;
constexpr size_t kMaxDescriptionBytes = 8192;
/// Steps a double counts exactly (time = step dt, gids and counts travel in doubles).
constexpr double kMaxSteps = 9007199254740992.0;  // 2^53
/// Largest lattice index along one axis (HcpLattice keeps them in int).
constexpr double kMaxAxis = 2147483647.0;
/// The boundary rows move V dt per step; beyond a twentieth of an element
/// diameter a contact goes from first touch to deep overlap in a few steps
/// and the drift, not the laws, decides the load.
constexpr double kMaxDriftPerStep = 0.05;

std::string num(double v) {
  if (!std::isfinite(v) || v == 0.0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  return shortestDecimal(v);
}

std::string sig(double v, int digits = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

double layerSpacing(const Config& c) { return c.ice.diameter * std::sqrt(2.0 / 3.0); }
double rowSpacing(const Config& c) { return c.ice.diameter * std::sqrt(3.0) / 2.0; }

/// Width of the sheet's interior in y: centres of its first and last rows [m].
double interiorWidth(const Config& c) {
  return std::floor(c.ice.width / rowSpacing(c) + 1e-9) * rowSpacing(c);
}

/// Reads "Key: value kB" of /proc/meminfo [bytes]; negative when absent.
double meminfo(const char* key) {
  std::ifstream in("/proc/meminfo");
  std::string k, unit;
  double v = 0.0;
  while (in >> k >> v) {
    std::getline(in, unit);
    if (k == std::string(key) + ":") return v * 1024.0;
  }
  return -1.0;
}

/// A number in a file ("max" or absent: negative).
double fileNumber(const char* path) {
  std::ifstream in(path);
  std::string s;
  if (!(in >> s) || s == "max") return -1.0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' ? v : -1.0;
}

}  // namespace

void checkCaseFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ConfigError("case file", path, "cannot be opened for reading; check the path");
  if (S_ISDIR(st.st_mode))
    throw ConfigError("case file", path,
                      "is a directory, not a case file: give the TOML file of a case (e.g. "
                      "inputs/demo.toml)");
  if (!S_ISREG(st.st_mode))
    throw ConfigError("case file", path,
                      "is not a regular file (a device, pipe or socket), not a case file: give the "
                      "TOML file of a case (e.g. inputs/demo.toml)");
  if (st.st_size == 0)
    throw ConfigError("case file", path,
                      "is empty, not a case file: a case gives at least [ice] youngs_modulus or "
                      "normal_stiffness (icedem config --defaults lists every key)");
}

SheetSize sheetSize(const Config& c) {
  // The formulas of HcpLattice's constructor, in doubles.
  SheetSize s;
  const double nb = c.ice.boundary_rows;
  s.nx = std::floor(c.ice.length / c.ice.diameter + 1e-9) + 1.0 + nb;
  s.ny = std::floor(c.ice.width / rowSpacing(c) + 1e-9) + 1.0 + 2.0 * nb;
  s.nz = std::max(1.0, std::round(c.ice.thickness / layerSpacing(c)));
  s.count = s.nx * s.ny * s.nz;
  s.peak = s.count;
  s.gids = s.count;
  if (c.ice.feed) {
    const double sheet = nb * c.ice.diameter + c.ice.length;
    s.peak = s.count * std::max(1.0, domainLengthWithFeed(c) / sheet);
    const double columns = std::floor(c.ice.speed * c.time.end_time / c.ice.diameter) + 1.0;
    s.gids = s.count + columns * s.ny * s.nz;
  }
  return s;
}

void checkInputLimits(const Config& c, const ModelParameters& m) {
  if (c.case_.name.size() > kMaxNameBytes)
    throw ConfigError("case.name", "<" + std::to_string(c.case_.name.size()) + " characters>",
                      "expected a name of at most " + std::to_string(kMaxNameBytes) +
                          " characters (it is stored in every output file)");
  if (c.case_.description.size() > kMaxDescriptionBytes)
    throw ConfigError("case.description",
                      "<" + std::to_string(c.case_.description.size()) + " characters>",
                      "expected a text of at most " + std::to_string(kMaxDescriptionBytes) +
                          " characters (the configuration is stored as one HDF5 attribute of "
                          "each output file); keep longer notes beside the case file");

  const double dz = layerSpacing(c);
  if (c.ice.thickness < 0.5 * dz)
    throw ConfigError("ice.thickness", num(c.ice.thickness),
                      "thinner than half the HCP layer spacing (" + sig(dz) +
                          " m for ice.element_diameter = " + num(c.ice.diameter) +
                          " m): no layer fits; expected ice.thickness >= " + sig(0.5 * dz) +
                          " m, or a smaller ice.element_diameter");

  const SheetSize s = sheetSize(c);
  if (!(s.nx <= kMaxAxis) || !(s.ny <= kMaxAxis) || !(s.nz <= kMaxAxis) || !(s.count <= kMaxSteps))
    throw ConfigError("ice.element_diameter", num(c.ice.diameter),
                      "gives a lattice of " + sig(s.nx) + " x " + sig(s.ny) + " x " + sig(s.nz) +
                          " = " + sig(s.count) +
                          " elements, beyond what icedem can index (2^31 per axis, 2^53 in "
                          "all): expected a larger element diameter or a smaller ice.length, "
                          "ice.width, ice.thickness");

  if (!(m.dt > 0.0) || !std::isfinite(m.dt))
    throw ConfigError("ice.density", num(c.ice.density),
                      "gives a time step of " + sig(m.dt) +
                          " s (the damped stability bound, from ice.density, ice.element_diameter "
                          "and the modulus): "
                          "expected "
                          "physical ice properties");
  const double steps = c.time.end_time / m.dt;
  if (!(steps <= kMaxSteps)) {
    const std::string beyond = ", more than the 2^53 steps a run can count: expected ";
    if (c.time.dt > 0.0)
      throw ConfigError("time.dt", num(c.time.dt),
                        "gives " + sig(steps) +
                            " steps to time.end_time = " + num(c.time.end_time) + " s" + beyond +
                            "a larger time.dt (0: the default step) or a shorter time.end_time");
    throw ConfigError("time.end_time", num(c.time.end_time),
                      "needs " + sig(steps) + " steps of dt = " + sig(m.dt) +
                          " s (the damped stability bound, from ice.density, ice.element_diameter "
                          "and the modulus)" +
                          beyond + "a shorter time.end_time or physical ice properties");
  }

  const double drift = c.ice.speed * m.dt;
  if (!(drift <= kMaxDriftPerStep * c.ice.diameter))
    throw ConfigError(
        "ice.speed", num(c.ice.speed),
        "moves the ice " + sig(drift / c.ice.diameter) + " element diameters per step (dt = " +
            sig(m.dt) + " s); contacts need at most " + sig(kMaxDriftPerStep) +
            ": expected ice.speed <= " + sig(kMaxDriftPerStep * c.ice.diameter / m.dt) + " m/s");

  if (c.pile.y >= 0.0) {
    const double w = interiorWidth(c), rp = 0.5 * c.pile.diameter;
    if (c.pile.y + rp < 0.0 || c.pile.y - rp > w)
      throw ConfigError("pile.y", num(c.pile.y),
                        "puts the pile (diameter " + num(c.pile.diameter) +
                            " m) beside the sheet, whose interior spans y = 0 to " + sig(w, 4) +
                            " m: the ice would never touch it; expected pile.y in [0, " +
                            sig(w, 4) + "], or < 0 to centre it");
  }
}

std::vector<std::string> inputWarnings(const Config& c, const ModelParameters& m) {
  std::vector<std::string> out;
  // physics.md §7: the sheet must outlast the run, L >= V t_end + 2 Dp
  // (a fed sheet does by construction, physics.md §10).
  const double need = c.ice.speed * c.time.end_time + 2.0 * c.pile.diameter;
  if (!c.ice.feed && c.ice.length < need) {
    std::ostringstream os;
    os << "warning: ice.length = " << c.ice.length << " m is shorter than V t_end + 2 Dp = " << need
       << " m: the sheet's x- boundary rows reach the pile before the end of the run";
    out.push_back(os.str());
  }
  // A one-layer sheet has all its bonds in the sheet's plane: pressed on the
  // pile it bears the compression along them and breaks few (no inclined
  // bonds to shear, no layers to spall). Measured (docs/validation.md, "One
  // layer does not crush"): peaks of 10-12 MN against 0.5-1.5 MN with three
  // layers, the same sheet and pile. Two layers: the element whose layer
  // spacing is half the thickness.
  if (m.layers == 1)
    out.push_back("warning: the sheet is one layer (ice.thickness = " + num(c.ice.thickness) +
                  " m, ice.element_diameter = " + num(c.ice.diameter) +
                  " m): its bonds all lie in the sheet's plane and bear the pile's compression "
                  "without crushing, at several times the load of two or more layers "
                  "(docs/validation.md, \"One layer does not crush\"); for crushing give "
                  "ice.element_diameter <= " +
                  sig(c.ice.diameter * (0.5 * c.ice.thickness) / layerSpacing(c), 3) +
                  " m (two layers) or ice.layers >= 2");
  if (c.pile.y >= 0.0) {
    const double w = interiorWidth(c), rp = 0.5 * c.pile.diameter;
    if (c.pile.y - rp < 0.0 || c.pile.y + rp > w)
      out.push_back("warning: pile.y = " + num(c.pile.y) + " m: the pile (diameter " +
                    num(c.pile.diameter) + " m) stands partly beside the sheet (y = 0 to " +
                    sig(w, 4) + " m)");
  }
  return out;
}

double bytesPerParticle() {
  // The state (migration record), bond and neighbour indices, counters and
  // per-step scratch arrays of ParticleStore, and the CPU's pair scratch.
  return kParticleRecordWords * 8.0 + kMaxBonds * 4.0 + kMaxNeighbors * 4.0 + 4 + 10 * 8.0 +
         4 * 4.0 + PairLists::bytesPerParticle();
}

double estimatedBytesPerRank(double count, int ranks, double gids) {
  // Owned particles plus ghosts (10 % allowance), and the 4-byte gid map of
  // the whole sheet on every rank (ARCHITECTURE.md, data model).
  return bytesPerParticle() * 1.1 * count / std::max(1, ranks) + 4.0 * (gids >= 0.0 ? gids : count);
}

double availableBytesPerRank(int local_ranks) {
  double avail = meminfo("MemAvailable");
  // A cgroup (a batch job's, a container's) may allow less than the node has.
  const double v2 = fileNumber("/sys/fs/cgroup/memory.max");
  if (v2 > 0.0) {
    const double used = std::max(0.0, fileNumber("/sys/fs/cgroup/memory.current"));
    avail = avail < 0.0 ? v2 - used : std::min(avail, v2 - used);
  }
  const double v1 = fileNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes");
  if (v1 > 0.0 && v1 < 1e18) {
    const double used = std::max(0.0, fileNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes"));
    avail = avail < 0.0 ? v1 - used : std::min(avail, v1 - used);
  }
  if (avail < 0.0) return -1.0;
  return avail / std::max(1, local_ranks);
}

void checkMemory(const Config& c, int ranks, double available) {
  if (available < 0.0) return;
  const SheetSize s = sheetSize(c);
  const double need = estimatedBytesPerRank(s.peak, ranks, s.gids);
  if (need <= available) return;
  const std::string held =
      c.ice.feed ? sig(s.peak) + " elements in the fed domain at most (ice.feed)" : "";
  throw ConfigError("ice.element_diameter", num(c.ice.diameter),
                    "gives a sheet of " + sig(s.count) + " elements" +
                        (held.empty() ? "" : ", " + held + ",") + " that needs about " +
                        sig(need / 1e9) + " GB per rank on " + std::to_string(ranks) +
                        (ranks == 1 ? " rank" : " ranks") + ", but " + sig(available / 1e9) +
                        " GB are available per rank here: expected more ranks (or nodes), a "
                        "larger element diameter or a smaller sheet");
}

}  // namespace icedem
