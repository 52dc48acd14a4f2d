// The CUDA backend against the CPU backend (label gpu). Every test skips
// when no CUDA device is visible, except the one that checks the error
// message given in that case. Run at 1 rank, or at 2 ranks sharing one GPU
// (ghost packing on the device); each comparison is combined over ranks.
//
// Tolerances (docs/gpu.md): both backends run the same kernel bodies in
// double precision; the GPU build of the physics uses --fmad=false by
// default, so CPU and GPU differ only where the CUDA and glibc versions of
// pow/log/exp differ in the last bit. Until the first bond fails the motion
// is smooth and such differences stay near 1e-13 (measured figures in
// docs/gpu.md); 1e-9 relative to the largest value of each quantity is the
// bound. After fracture, the two runs are two samples of one chaotic
// process: an ensemble of CPU runs with the normal stiffness perturbed by
// 1e-10..6e-10 gave failures within 0.3% and mean load within 0.05% of
// each other on this case; the bounds are 3% (at least 5 bonds) and 1%.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gpu_backend.hpp"
#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/particle_store.hpp"
#include "icedem/physics/bond_state.hpp"
#include "icedem/simulation.hpp"
#include "particle_system_gpu.hpp"
#include "store_compare.hpp"

using namespace icedem;

namespace {

#define ICEDEM_REQUIRE_GPU()                                          \
  do {                                                                \
    if (gpuDeviceCount() == 0) GTEST_SKIP() << "no CUDA device here"; \
  } while (0)

/// The checkout (the build tree's path, or ICEDEM_SOURCE_DIR from the
/// environment when the binary runs from a bundle elsewhere).
std::string sourceDir() {
  const char* e = std::getenv("ICEDEM_SOURCE_DIR");
  return e && *e ? std::string(e) : std::string(ICEDEM_SOURCE_DIR);
}

Config loadCase(const std::string& rel, BackendKind b, std::vector<std::string> overrides = {}) {
  Config c = loadConfig(sourceDir() + "/" + rel, overrides);
  c.run.backend = b;
  return c;
}

RunOptions quiet() {
  RunOptions o;
  o.write_history = false;
  o.progress = false;
  return o;
}

bool isRoot() { return Communicator::world().isRoot(); }

/// max |a - b| / max |b| over one group of quantities (0 when both vanish).
struct Rel {
  double num = 0.0, den = 0.0;
  void add(double a, double b) {
    num = std::max(num, std::fabs(a - b));
    den = std::max(den, std::fabs(b));
  }
  double value() const { return den > 0.0 ? num / den : num; }
};

enum Group { kDisp, kVel, kSpin, kForce, kTorque, kBond, kContact, kPileShear, kGroups };
const char* const kGroupNames[kGroups] = {"displacement",  "velocity",  "spin",
                                          "force",         "torque",    "bond state",
                                          "contact shear", "pile shear"};

/// Compares the owned particles of two systems by gid. Returns false (and
/// says why) when the sets or discrete states differ; fills `rel`.
bool compareStates(ParticleStore& a, ParticleStore& b, Rel* rel, std::string& why) {
  if (a.nOwned() != b.nOwned()) {
    why =
        "owned counts differ: " + std::to_string(a.nOwned()) + " vs " + std::to_string(b.nOwned());
    return false;
  }
  std::map<int64_t, int> at;
  for (int i = 0; i < b.nOwned(); ++i) at[b.gid[static_cast<size_t>(i)]] = i;
  for (int i = 0; i < a.nOwned(); ++i) {
    const size_t ia = static_cast<size_t>(i);
    const auto it = at.find(a.gid[ia]);
    if (it == at.end()) {
      why = "gid " + std::to_string(a.gid[ia]) + " owned on one backend only";
      return false;
    }
    const size_t ib = static_cast<size_t>(it->second);
    rel[kDisp].add(a.x[ia] - a.x0[ia], b.x[ib] - b.x0[ib]);
    rel[kDisp].add(a.y[ia] - a.y0[ia], b.y[ib] - b.y0[ib]);
    rel[kDisp].add(a.z[ia] - a.z0[ia], b.z[ib] - b.z0[ib]);
    rel[kVel].add(a.vx[ia], b.vx[ib]);
    rel[kVel].add(a.vy[ia], b.vy[ib]);
    rel[kVel].add(a.vz[ia], b.vz[ib]);
    rel[kSpin].add(a.wx[ia], b.wx[ib]);
    rel[kSpin].add(a.wy[ia], b.wy[ib]);
    rel[kSpin].add(a.wz[ia], b.wz[ib]);
    rel[kForce].add(a.fx[ia], b.fx[ib]);
    rel[kForce].add(a.fy[ia], b.fy[ib]);
    rel[kForce].add(a.fz[ia], b.fz[ib]);
    rel[kTorque].add(a.tx[ia], b.tx[ib]);
    rel[kTorque].add(a.ty[ia], b.ty[ib]);
    rel[kTorque].add(a.tz[ia], b.tz[ib]);
    rel[kPileShear].add(a.pds_x[ia], b.pds_x[ib]);
    rel[kPileShear].add(a.pds_y[ia], b.pds_y[ib]);
    rel[kPileShear].add(a.pds_z[ia], b.pds_z[ib]);
    for (int s = 0; s < kMaxBonds; ++s) {
      const size_t ka = ia * kMaxBonds + static_cast<size_t>(s),
                   kb = ib * kMaxBonds + static_cast<size_t>(s);
      if (a.bond_partner[ka] != b.bond_partner[kb] || a.bond_status[ka] != b.bond_status[kb]) {
        why = "bond slot " + std::to_string(s) + " of gid " + std::to_string(a.gid[ia]) +
              " differs in partner or status";
        return false;
      }
#define ICEDEM_CMP(name) rel[kBond].add(a.name[ka], b.name[kb]);
      ICEDEM_BOND_REALS(ICEDEM_CMP)
#undef ICEDEM_CMP
    }
    // Contacts by partner gid (slot choice is deterministic, but compare by
    // meaning: the stored displacement of each touching partner).
    for (int c = 0; c < kMaxContacts; ++c) {
      const size_t ka = ia * kMaxContacts + static_cast<size_t>(c);
      const int64_t pg = a.contact_partner[ka];
      if (pg < 0) continue;
      bool found = false;
      for (int d = 0; d < kMaxContacts && !found; ++d) {
        const size_t kb = ib * kMaxContacts + static_cast<size_t>(d);
        if (b.contact_partner[kb] != pg) continue;
        found = true;
        rel[kContact].add(a.cs_x[ka], b.cs_x[kb]);
        rel[kContact].add(a.cs_y[ka], b.cs_y[kb]);
        rel[kContact].add(a.cs_z[ka], b.cs_z[kb]);
      }
      if (!found) {
        why = "contact of gid " + std::to_string(a.gid[ia]) + " with " + std::to_string(pg) +
              " on one backend only";
        return false;
      }
    }
  }
  return true;
}

/// Combines the comparison over ranks (max of each relative difference).
std::vector<double> combine(const Rel* rel, bool ok) {
  std::vector<double> v(kGroups + 1);
  for (int g = 0; g < kGroups; ++g) v[static_cast<size_t>(g)] = rel[g].value();
  v[kGroups] = ok ? 0.0 : 1.0;
  Communicator::world().maxAll(v);
  return v;
}

ParticleSystemGPU& gpuOf(Simulation& s) { return dynamic_cast<ParticleSystemGPU&>(s.particles()); }

/// The host emulation (tests/gpu/fake_cuda) runs the CPU's arithmetic: its
/// results must equal the CPU backend's bit for bit.
bool emulated(Simulation& s) { return std::strstr(gpuOf(s).deviceName(), "fake") != nullptr; }

}  // namespace

TEST(GpuBackend, ClearErrorWithoutDevice) {
  if (gpuDeviceCount() > 0) GTEST_SKIP() << "a CUDA device is present";
  try {
    makeParticleSystemGPU(10, 0);
    FAIL() << "makeParticleSystemGPU succeeded without a device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no usable CUDA device"), std::string::npos) << e.what();
  }
}

TEST(GpuBackend, WholeStateRoundTripIsExact) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  Simulation sim(loadCase("tests/cases/tiny.toml", BackendKind::Cuda), comm, quiet());
  sim.setup();
  for (int k = 0; k < 700; ++k) sim.step();  // past first contact: contacts and pile shear in use
  ParticleSystemGPU& g = gpuOf(sim);
  EXPECT_TRUE(g.deviceCurrent());
  g.syncToHost();
  EXPECT_TRUE(g.deviceCurrent());  // a copy for the host; the device stays authoritative
  const ParticleStore before = g.host();
  g.syncToDevice();  // uploads the host copy (transposed back to slot-major)
  // Poison the host copy: what comes back must come from the device.
  ParticleStore& h = g.host();
  std::fill(h.x.begin(), h.x.end(), -7.0);
  std::fill(h.us_x.begin(), h.us_x.end(), -7.0);
  std::fill(h.contact_partner.begin(), h.contact_partner.end(), -7);
  g.syncToHost();
  EXPECT_EQ(differingArrays(before, h), "") << "differ after a device round trip";
  if (isRoot())
    std::printf("[ gpu      ] %s on %s: tiny round trip %.3g MB each way\n", g.arithmetic(),
                g.deviceName(), g.lastSyncBytes() / 1e6);
}

namespace {

/// Sets (a value) or unsets (nullptr) environment variables for one scope.
class ScopedEnv {
 public:
  explicit ScopedEnv(std::vector<std::pair<std::string, const char*>> vars) {
    for (const auto& v : vars) {
      const char* old = std::getenv(v.first.c_str());
      m_old.emplace_back(v.first, old ? std::string(old) : std::string(), old != nullptr);
      if (v.second)
        setenv(v.first.c_str(), v.second, 1);
      else
        unsetenv(v.first.c_str());
    }
  }
  ~ScopedEnv() {
    for (const auto& o : m_old)
      if (std::get<2>(o))
        setenv(std::get<0>(o).c_str(), std::get<1>(o).c_str(), 1);
      else
        unsetenv(std::get<0>(o).c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::vector<std::tuple<std::string, std::string, bool>> m_old;
};

/// The tiny case on the GPU backend for `steps` steps under the environment
/// `env` (the launch knobs), asking the tuner again at step `retune_at` (> 0)
/// when the sheet moves and touches the pile, after removing the cache file
/// `forget` (so it measures again); the whole state at the end.
struct TinyRun {
  ParticleStore state;
  std::string launch, at_setup, mid_run;  ///< the shape; the decisions
};
TinyRun runTiny(int steps, int retune_at, std::vector<std::pair<std::string, const char*>> env,
                const std::string& forget = "") {
  ScopedEnv scoped(std::move(env));
  Simulation sim(loadCase("tests/cases/tiny.toml", BackendKind::Cuda), Communicator::world(),
                 quiet());
  sim.setup();
  ParticleSystemGPU& g = gpuOf(sim);
  TinyRun r;
  r.at_setup = g.forceLaunchDecision();
  for (int k = 1; k <= steps; ++k) {
    if (k == retune_at) {
      if (!forget.empty()) std::filesystem::remove(forget);
      g.retuneForces();
      sim.step();
      r.mid_run = g.forceLaunchDecision();
      continue;
    }
    sim.step();
  }
  r.launch = g.forceLaunch();
  g.syncToHost();
  r.state = g.host();
  return r;
}

}  // namespace

// The launch tuner (cuda/gpu_autotune.cu) times the force kernel's
// candidate shapes, which update bond and contact histories in place, on a
// scratch copy of the state: a run that tunes, one that reads the choice
// from the cache and one with each shape fixed by a knob must end in the
// same state, bit for bit, as one that never tunes. The tuner is asked
// again mid-run (velocities, contacts and pile contact nonzero), where a
// timed launch on the real state would advance every history several
// steps. On a GPU every shape is really another kernel (launch bounds,
// block size, the split): this checks they compute the same bits.
TEST(GpuBackend, TunedLaunchGivesTheSameBits) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  // Past first contact (~590) and, on a GPU, past the first failure (858).
  const bool emu = [] {
    const std::unique_ptr<ParticleSystem> probe = makeParticleSystemGPU(1, 0);
    return std::strstr(dynamic_cast<ParticleSystemGPU&>(*probe).deviceName(), "fake") != nullptr;
  }();
  const int steps = emu ? 640 : 900, retune_at = emu ? 620 : 700;
  const std::string cache =
      (std::filesystem::temp_directory_path() / ("icedem_tune_test_" + std::to_string(::getpid()) +
                                                 "_" + std::to_string(comm.rank()) + ".json"))
          .string();
  std::filesystem::remove(cache);
  const std::vector<std::pair<std::string, const char*>> no_knobs = {
      {"ICEDEM_GPU_FORCE_BOUNDS", nullptr},   {"ICEDEM_GPU_FORCE_SPLIT", nullptr},
      {"ICEDEM_GPU_FORCE_BLOCK", nullptr},    {"ICEDEM_GPU_FORCE_BLOCKS_PER_SM", nullptr},
      {"ICEDEM_GPU_FORCE_CARVEOUT", nullptr}, {"ICEDEM_GPU_TUNE_CACHE", cache.c_str()}};
  auto with = [&](std::vector<std::pair<std::string, const char*>> more) {
    auto e = no_knobs;
    e.insert(e.end(), more.begin(), more.end());
    return e;
  };
  const TinyRun ref = runTiny(steps, 0, with({{"ICEDEM_GPU_TUNE", "0"}}));
  EXPECT_EQ(ref.launch, "lb4");
  EXPECT_NE(ref.at_setup.find("off"), std::string::npos) << ref.at_setup;
  // Measured at setup (velocities zero) and again mid-run.
  const TinyRun tuned = runTiny(steps, retune_at, with({{"ICEDEM_GPU_TUNE", "1"}}), cache);
  EXPECT_NE(tuned.at_setup.find("measured"), std::string::npos) << tuned.at_setup;
  EXPECT_NE(tuned.mid_run.find("measured"), std::string::npos) << tuned.mid_run;
  EXPECT_EQ(differingArrays(tuned.state, ref.state), "") << "tuned (" << tuned.launch << ")";
  const TinyRun cached = runTiny(steps, 0, with({{"ICEDEM_GPU_TUNE", "1"}}));
  EXPECT_NE(cached.at_setup.find("from the cache"), std::string::npos) << cached.at_setup;
  EXPECT_EQ(cached.launch, tuned.launch);
  EXPECT_EQ(differingArrays(cached.state, ref.state), "") << "cached (" << cached.launch << ")";
  // Every candidate fixed by its knobs (which override the tuner). In the
  // emulation only the split runs other code than lb4.
  const std::vector<const char*> knobs =
      emu ? std::vector<const char*>{"4s"} : std::vector<const char*>{"5", "4s", "5s", "6s", "0"};
  for (const char* knob : knobs) {
    const std::string b(knob, 1);
    const bool split = knob[1] == 's';
    const TinyRun fixed = runTiny(steps, 0,
                                  with({{"ICEDEM_GPU_TUNE", "1"},
                                        {"ICEDEM_GPU_FORCE_BOUNDS", b.c_str()},
                                        {"ICEDEM_GPU_FORCE_SPLIT", split ? "1" : "0"}}));
    EXPECT_NE(fixed.at_setup.find("overrides the tuner"), std::string::npos) << fixed.at_setup;
    EXPECT_EQ(differingArrays(fixed.state, ref.state), "") << "fixed " << fixed.launch;
  }
  if (isRoot())
    std::printf(
        "[ gpu      ] tuned launch %s: the same bits as lb4 and every candidate after %d "
        "steps (%s)\n",
        tuned.launch.c_str(), steps, tuned.mid_run.c_str());
  std::filesystem::remove(cache);
}

TEST(GpuBackend, NeighbourListsAndFirstForcesMatchCpu) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  Simulation cpu(loadCase("tests/cases/tiny.toml", BackendKind::Cpu), comm, quiet());
  Simulation gpu(loadCase("tests/cases/tiny.toml", BackendKind::Cuda), comm, quiet());
  cpu.setup();
  gpu.setup();
  gpu.particles().syncToHost();
  ParticleStore& a = gpu.particles().host();
  ParticleStore& b = cpu.particles().host();
  ASSERT_EQ(a.nOwned(), b.nOwned());
  ASSERT_EQ(a.nTotal(), b.nTotal());
  int bad = 0;
  for (int i = 0; i < a.nOwned(); ++i) {
    const size_t k = static_cast<size_t>(i);
    ASSERT_EQ(a.gid[k], b.gid[k]);  // same lattice, same layout
    if (a.nbr_count[k] != b.nbr_count[k]) {
      ++bad;
      continue;
    }
    for (int m = 0; m < a.nbr_count[k]; ++m) {
      const size_t s = k * kMaxNeighbors + static_cast<size_t>(m);
      if (a.gid[static_cast<size_t>(a.nbr[s])] != b.gid[static_cast<size_t>(b.nbr[s])]) ++bad;
    }
    for (int s = 0; s < kMaxBonds; ++s) {
      const size_t q = k * kMaxBonds + static_cast<size_t>(s);
      if (a.bond_local[q] != b.bond_local[q]) ++bad;
    }
  }
  EXPECT_EQ(comm.sumAll(static_cast<int64_t>(bad)), 0) << "neighbour lists or bond partners differ";
  // The force parts (computed while the ghosts travel, and after): the same
  // particles as the CPU's, whose partition tests/mpi checks.
  for (ForcePart part : {ForcePart::Interior, ForcePart::Halo}) {
    const bool same = gpu.particles().forcePartList(part) == cpu.particles().forcePartList(part);
    EXPECT_FALSE(comm.anyAll(!same)) << "force part " << static_cast<int>(part) << " differs";
  }
  const int64_t halo =
      comm.sumAll(static_cast<int64_t>(gpu.particles().forcePartList(ForcePart::Halo).size()));
  EXPECT_EQ(halo > 0, comm.size() > 1)
      << halo << " particles read ghosts on " << comm.size() << " ranks";
  Rel rel[kGroups];
  std::string why;
  const bool ok = compareStates(a, b, rel, why);
  EXPECT_TRUE(ok) << why;
  const std::vector<double> r = combine(rel, ok);
  EXPECT_LE(r[kForce], emulated(gpu) ? 0.0 : 1e-12) << "forces at t = 0";
  if (isRoot())
    std::printf("[ gpu      ] forces at t = 0: max relative difference %.3g\n", r[kForce]);
}

TEST(CpuVsGpu, AgreeBeforeTheFirstBondFails) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  Simulation cpu(loadCase("tests/cases/tiny.toml", BackendKind::Cpu), comm, quiet());
  Simulation gpu(loadCase("tests/cases/tiny.toml", BackendKind::Cuda), comm, quiet());
  cpu.setup();
  gpu.setup();
  Rel rel[kGroups];
  Rel pile;
  bool ok = true;
  std::string why;
  int64_t steps = 0, touching_steps = 0;
  int64_t first_fail_cpu = -1, first_fail_gpu = -1;
  const int64_t max_steps = cpu.model().steps;
  for (int64_t k = 0; k < max_steps; ++k) {
    cpu.step();
    gpu.step();
    // The counts every step (a run reads them at history samples only).
    cpu.collectCounts();
    gpu.collectCounts();
    if (cpu.failuresTotal() > 0 && first_fail_cpu < 0) first_fail_cpu = cpu.stepIndex();
    if (gpu.failuresTotal() > 0 && first_fail_gpu < 0) first_fail_gpu = gpu.stepIndex();
    if (first_fail_cpu >= 0 || first_fail_gpu >= 0) break;
    ++steps;
    pile.add(gpu.pile().load().fx, cpu.pile().load().fx);
    if (cpu.sample().pile_contacts > 0) ++touching_steps;
    if (k % 10 == 0 && ok) {
      gpu.particles().syncToHost();  // a copy: the device stays authoritative
      ok = compareStates(gpu.particles().host(), cpu.particles().host(), rel, why);
    }
  }
  // Let the later one reach its first failure too (for the report).
  for (int k = 0; k < 2000 && (first_fail_cpu < 0 || first_fail_gpu < 0); ++k) {
    if (first_fail_cpu < 0) {
      cpu.step();
      cpu.collectCounts();
      if (cpu.failuresTotal() > 0) first_fail_cpu = cpu.stepIndex();
    }
    if (first_fail_gpu < 0) {
      gpu.step();
      gpu.collectCounts();
      if (gpu.failuresTotal() > 0) first_fail_gpu = gpu.stepIndex();
    }
  }
  EXPECT_TRUE(ok) << why;
  const std::vector<double> r = combine(rel, ok);
  if (isRoot()) {
    std::printf(
        "[ gpu      ] %s: %lld steps compared before the first failure (%lld with pile contact); "
        "first failure at step %lld on the CPU, %lld on the GPU\n",
        gpuOf(gpu).arithmetic(), static_cast<long long>(steps),
        static_cast<long long>(touching_steps), static_cast<long long>(first_fail_cpu),
        static_cast<long long>(first_fail_gpu));
    for (int g = 0; g < kGroups; ++g)
      std::printf("[ gpu      ]   max relative difference %-14s %.3g\n", kGroupNames[g],
                  r[static_cast<size_t>(g)]);
    std::printf("[ gpu      ]   max relative difference %-14s %.3g\n", "pile load Fx",
                pile.value());
  }
  EXPECT_GT(touching_steps, 10) << "the window before failure must include pile contact";
  const double tol = emulated(gpu) ? 0.0 : 1e-9;
  for (int g = 0; g < kGroups; ++g) EXPECT_LE(r[static_cast<size_t>(g)], tol) << kGroupNames[g];
  EXPECT_LE(pile.value(), tol) << "pile load";
  if (emulated(gpu)) {
    EXPECT_EQ(first_fail_cpu, first_fail_gpu);
  }
}

TEST(CpuVsGpu, StatisticsAgreeAfterFracture) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  const std::vector<std::string> ov = {"time.end_time=0.1"};
  Simulation cpu(loadCase("tests/cases/tiny.toml", BackendKind::Cpu, ov), comm, quiet());
  Simulation gpu(loadCase("tests/cases/tiny.toml", BackendKind::Cuda, ov), comm, quiet());
  cpu.setup();
  gpu.setup();
  const int64_t n = cpu.model().steps;
  double sum_c = 0, sum_g = 0;
  int64_t counted = 0;
  for (int64_t k = 0; k < n; ++k) {
    cpu.step();
    gpu.step();
    if (cpu.time() >= 0.01) {  // the crushing window [0.01, 0.1] s
      sum_c += cpu.pile().load().fx;
      sum_g += gpu.pile().load().fx;
      ++counted;
    }
  }
  ASSERT_GT(counted, 0);
  const double mean_c = sum_c / static_cast<double>(counted),
               mean_g = sum_g / static_cast<double>(counted);
  const int64_t fc = cpu.failuresTotal(), fg = gpu.failuresTotal();
  if (isRoot()) {
    std::printf(
        "[ gpu      ] %s, t = 0.1 s (%lld steps): failures CPU %lld GPU %lld; mean Fx over "
        "[0.01, 0.1] s CPU %.6g N GPU %.6g N (relative %.3g)\n",
        gpuOf(gpu).arithmetic(), static_cast<long long>(n), static_cast<long long>(fc),
        static_cast<long long>(fg), mean_c, mean_g, std::fabs(mean_g - mean_c) / std::fabs(mean_c));
  }
  EXPECT_GT(fc, 50) << "the case must fracture for this comparison to mean anything";
  if (emulated(gpu)) {
    EXPECT_EQ(fg, fc);
    EXPECT_EQ(mean_g, mean_c);
    // Every array after 440 failures, the broken bonds' final states and
    // statuses included (with shared bond copies the download settles them:
    // kernels/bond_copies.hpp).
    gpu.particles().syncToHost();
    Rel rel[kGroups];
    std::string why;
    const bool ok = compareStates(gpu.particles().host(), cpu.particles().host(), rel, why);
    EXPECT_TRUE(ok) << why;
    const std::vector<double> r = combine(rel, ok);
    for (int q = 0; q < kGroups; ++q) EXPECT_EQ(r[static_cast<size_t>(q)], 0.0) << kGroupNames[q];
  }
  EXPECT_LE(std::llabs(fg - fc), std::max<int64_t>(5, (3 * fc + 99) / 100)) << "failures";
  EXPECT_LE(std::fabs(mean_g - mean_c), 0.01 * std::fabs(mean_c)) << "mean load";
}

// Rebuilds on the device: with a rebuild forced every 16 steps and the inner
// slab cuts moved by an element diameter one way, then the other, particles
// migrate in both directions at 2 and more ranks, yet no rebuild copies the whole state: only
// migrant records, ghost records and the owned x cross. The state must still equal the CPU
// backend's, which does the same migration on the host (bit for bit with
// --fmad=false: the same bodies, the same stable compaction order).
TEST(GpuBackend, RebuildsMoveOnlyMigrantsAndGhosts) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  // Slabs fixed after setup's cut: the drifting sheet (1 m/s) crosses them.
  const std::vector<std::string> ov = {"neighbor.rebalance_interval=0"};
  Simulation cpu(loadCase("tests/cases/tiny.toml", BackendKind::Cpu, ov), comm, quiet());
  Simulation gpu(loadCase("tests/cases/tiny.toml", BackendKind::Cuda, ov), comm, quiet());
  cpu.setup();
  gpu.setup();
  ParticleSystemGPU& g = gpuOf(gpu);
  const long long up0 = g.copiesToDevice(), down0 = g.copiesToHost();
  EXPECT_EQ(up0, 1) << "setup uploads the generated lattice once";
  const int64_t rebuilds0 = gpu.timers().rebuilds;
  // 640 steps: past first contact (~590), before the first failure (858 at
  // the default step), where the GPU matched the CPU bit for bit.
  const std::vector<double> cuts0 = gpu.decomposition().cuts();
  const double shift = cpu.config().ice.diameter;
  for (int k = 1; k <= 640; ++k) {
    if (k == 100 || k == 400) {  // same cuts on both backends: the same migrants
      std::vector<double> c = cuts0;
      for (size_t r = 1; r + 1 < c.size(); ++r) c[r] += k == 100 ? shift : -shift;
      cpu.decomposition().setCuts(c);
      gpu.decomposition().setCuts(c);
    }
    if (k % 16 == 0) {
      cpu.requestRebuild();
      gpu.requestRebuild();
    }
    cpu.step();
    gpu.step();
  }
  EXPECT_EQ(g.copiesToDevice(), up0) << "a rebuild uploaded the whole state";
  EXPECT_EQ(g.copiesToHost(), down0) << "a rebuild downloaded the whole state";
  EXPECT_GE(gpu.timers().rebuilds - rebuilds0, 40);
  const int64_t migrated = comm.sumAll(gpu.timers().migrated);
  EXPECT_EQ(migrated, comm.sumAll(cpu.timers().migrated));
  if (comm.size() > 1) {
    EXPECT_GT(migrated, 0) << "the test must migrate particles to mean anything";
  }
  ASSERT_EQ(gpu.particles().nOwned(), cpu.particles().nOwned());
  g.syncToHost();
  Rel rel[kGroups];
  std::string why;
  const bool ok = compareStates(g.host(), cpu.particles().host(), rel, why);
  EXPECT_TRUE(ok) << why;
  const std::vector<double> r = combine(rel, ok);
  // Bit for bit in the emulation; 1e-9 on a GPU (the bound of the test above).
  const double bound = emulated(gpu) ? 0.0 : 1e-9;
  for (int q = 0; q < kGroups; ++q) EXPECT_LE(r[static_cast<size_t>(q)], bound) << "group " << q;
  EXPECT_EQ(gpu.failuresTotal(), cpu.failuresTotal());
  if (isRoot())
    std::printf(
        "[ gpu      ] %lld rebuilds, %lld particles migrated, no whole-state copy; "
        "largest relative difference to the CPU %.3g\n",
        static_cast<long long>(gpu.timers().rebuilds - rebuilds0), static_cast<long long>(migrated),
        *std::max_element(r.begin(), r.end()));
}

// Endless ice (physics.md §10): feed events create elements, add bonds to
// their partners, release a driven column and remove cleared elements, all
// in the backend's memory. Through the first removals the emulation must
// match the CPU bit for bit, and a GPU must never copy its whole state.
TEST(GpuBackend, FeedEventsEditTheStateInPlace) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  Simulation cpu(loadCase("tests/cases/feed_strip.toml", BackendKind::Cpu), comm, quiet());
  Simulation gpu(loadCase("tests/cases/feed_strip.toml", BackendKind::Cuda), comm, quiet());
  cpu.setup();
  gpu.setup();
  ParticleSystemGPU& g = gpuOf(gpu);
  const long long up0 = g.copiesToDevice(), down0 = g.copiesToHost();
  // Until 100 steps past the first removal (about 0.1 s: 11,000 steps).
  int64_t after = -1;
  for (int64_t k = 0; k < cpu.model().steps && after != 0; ++k) {
    cpu.step();
    gpu.step();
    if (after < 0 && cpu.feed()->state().removed > 0) after = 100;
    if (after > 0) --after;
  }
  ASSERT_EQ(after, 0) << "no element was removed: the test means nothing";
  EXPECT_EQ(g.copiesToDevice(), up0) << "a feed event uploaded the whole state";
  EXPECT_EQ(g.copiesToHost(), down0) << "a feed event downloaded the whole state";
  EXPECT_EQ(gpu.feed()->state().fed, cpu.feed()->state().fed);
  if (emulated(gpu)) {
    EXPECT_EQ(gpu.feed()->state().removed, cpu.feed()->state().removed);
    g.syncToHost();
    Rel rel[kGroups];
    std::string why;
    const bool ok = compareStates(g.host(), cpu.particles().host(), rel, why);
    EXPECT_TRUE(ok) << why;
    const std::vector<double> r = combine(rel, ok);
    for (int q = 0; q < kGroups; ++q) EXPECT_EQ(r[static_cast<size_t>(q)], 0.0) << kGroupNames[q];
  }
  if (isRoot())
    std::printf(
        "[ gpu      ] feed: %lld fed, %lld removed (CPU %lld) by step %lld, no whole-state "
        "copy\n",
        static_cast<long long>(gpu.feed()->state().fed),
        static_cast<long long>(gpu.feed()->state().removed),
        static_cast<long long>(cpu.feed()->state().removed),
        static_cast<long long>(gpu.stepIndex()));
}

// run.cuda_aware_mpi: the per-step ghost refresh hands device buffers to
// MPI. Where MPI cannot take them (a GPU with a non-CUDA-aware MPI, as on
// the lent machine) the run must refuse at once with the key and the fix;
// where it can (the emulation: its device memory is host memory) the
// history must be bit for bit the staged one's, since the same records
// arrive by either path. Meaningful at 2+ ranks (1 rank has no ghosts).
TEST(GpuBackend, GhostRefreshThroughDeviceBuffers) {
  ICEDEM_REQUIRE_GPU();
  const Communicator comm = Communicator::world();
  const std::vector<std::string> aware = {"run.cuda_aware_mpi=true"};
  try {
    Simulation cpu(loadCase("tests/cases/tiny.toml", BackendKind::Cpu, aware), comm, quiet());
    ADD_FAILURE() << "the CPU backend accepted run.cuda_aware_mpi = true";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run.cuda_aware_mpi"), std::string::npos) << e.what();
  }
  std::unique_ptr<Simulation> inplace;
  try {
    inplace = std::make_unique<Simulation>(
        loadCase("tests/cases/tiny.toml", BackendKind::Cuda, aware), comm, quiet());
  } catch (const std::runtime_error& e) {
    EXPECT_FALSE(Communicator::cudaAware()) << e.what();
    EXPECT_NE(std::string(e.what()).find("set run.cuda_aware_mpi = false"), std::string::npos)
        << e.what();
    if (isRoot())
      std::printf("[ gpu      ] MPI is not CUDA-aware: refused with \"%s\"\n", e.what());
    return;
  }
  Simulation staged(loadCase("tests/cases/tiny.toml", BackendKind::Cuda), comm, quiet());
  inplace->setup();
  staged.setup();
  for (int k = 0; k < 700; ++k) {  // past first contact
    inplace->step();
    staged.step();
  }
  EXPECT_EQ(inplace->failuresTotal(), staged.failuresTotal());
  EXPECT_EQ(inplace->pile().load().fx, staged.pile().load().fx);
  inplace->particles().syncToHost();
  staged.particles().syncToHost();
  Rel rel[kGroups];
  std::string why;
  const bool ok = compareStates(inplace->particles().host(), staged.particles().host(), rel, why);
  EXPECT_TRUE(ok) << why;
  const std::vector<double> r = combine(rel, ok);
  for (int q = 0; q < kGroups; ++q) EXPECT_EQ(r[static_cast<size_t>(q)], 0.0) << "group " << q;
  if (isRoot())
    std::printf("[ gpu      ] ghosts through device buffers (%d ranks): same state as staged\n",
                comm.size());
}

// The Bohai case (594,000 particles) on one GPU: setup, the whole-state
// copies that a rebuild with migration costs in this first version, a
// forced rebuild, and CPU-vs-GPU forces after a few steps. Large: runs only
// with ICEDEM_GPU_BIG=1 (tools/gpu-check.sh sets it).
TEST(GpuBackend, BohaiWholeStateCopiesAndForces) {
  ICEDEM_REQUIRE_GPU();
  const char* big = std::getenv("ICEDEM_GPU_BIG");
  if (!big || std::strcmp(big, "1") != 0) GTEST_SKIP() << "set ICEDEM_GPU_BIG=1 (large case)";
  const Communicator comm = Communicator::world();
  using C = std::chrono::steady_clock;
  auto secs = [](C::time_point a) { return std::chrono::duration<double>(C::now() - a).count(); };
  Simulation gpu(loadCase("inputs/bohai_hybrid.toml", BackendKind::Cuda), comm, quiet());
  auto t = C::now();
  gpu.setup();
  const double setup_s = secs(t);
  Simulation cpu(loadCase("inputs/bohai_hybrid.toml", BackendKind::Cpu), comm, quiet());
  cpu.setup();
  for (int k = 0; k < 20; ++k) {
    cpu.step();
    gpu.step();
  }
  ParticleSystemGPU& g = gpuOf(gpu);
  g.syncToHost();
  const double to_host = g.lastSyncToHostSeconds(), bytes = g.lastSyncBytes();
  Rel rel[kGroups];
  std::string why;
  const bool ok = compareStates(g.host(), cpu.particles().host(), rel, why);
  EXPECT_TRUE(ok) << why;
  g.syncToDevice();
  const double to_device = g.lastSyncToDeviceSeconds();
  gpu.requestRebuild();
  t = C::now();
  gpu.step();
  const double rebuild_step = secs(t);
  t = C::now();
  for (int k = 0; k < 10; ++k) gpu.step();
  const double plain_step = secs(t) / 10.0;
  const std::vector<double> r = combine(rel, ok);
  if (isRoot())
    std::printf(
        "[ gpu      ] Bohai (%lld particles, %d ranks): setup %.2f s; whole state %.3g GB: "
        "to host %.3f s (%.2f GB/s), to device %.3f s (%.2f GB/s); a step with a forced "
        "rebuild %.3f s, a plain step %.5f s; after 20 steps relative difference force "
        "%.3g velocity %.3g bond state %.3g\n",
        static_cast<long long>(gpu.lattice().count()), comm.size(), setup_s, bytes / 1e9, to_host,
        bytes / 1e9 / to_host, to_device, bytes / 1e9 / to_device, rebuild_step, plain_step,
        r[kForce], r[kVel], r[kBond]);
  EXPECT_LT(r[kForce], 1e-9);
  EXPECT_LT(r[kVel], 1e-9);
  EXPECT_LT(r[kBond], 1e-9);
}
