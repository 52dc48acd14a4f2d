// Checkpoints on 1, 2 and 3 ranks: every state field of every particle comes
// back bit for bit, whichever rank wrote it and whichever reads it; the
// header holds step, counters, pile and cuts; a run restored in the same
// process continues exactly like the one that wrote the checkpoint; the
// configuration hash ignores only the keys that may differ on a restart.
// Whole runs, other rank counts and refusals: checkpoint_restart.py.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/core/for_each_host.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/kernels/pack.hpp"
#include "icedem/simulation.hpp"

using namespace icedem;

namespace {

Config tinyCase() { return loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/tiny.toml"); }

std::string workDir(const Communicator& comm) {
  const std::string d = std::string(ICEDEM_TEST_WORK_DIR) + "/np" + std::to_string(comm.size());
  comm.barrier();  // no rank still reads the previous test's files
  if (comm.isRoot()) {
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
  }
  comm.barrier();
  return d;
}

/// Full migration records of the owned particles, gathered on rank 0 and
/// sorted by gid (the record's first word after the reals).
std::vector<std::vector<double>> gatherRecords(const Communicator& comm, ParticleStore& s) {
  const int n = s.nOwned();
  std::vector<int32_t> idx(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) idx[static_cast<size_t>(i)] = i;
  std::vector<double> flat(static_cast<size_t>(n) * kParticleRecordWords);
  forEachHost(n, PackParticles{s.view(), idx.data(), flat.data()});
  const std::vector<double> all = comm.gatherv(flat, 0);
  std::vector<std::vector<double>> rec;
  for (size_t k = 0; k + kParticleRecordWords <= all.size(); k += kParticleRecordWords)
    rec.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(k),
                     all.begin() + static_cast<std::ptrdiff_t>(k + kParticleRecordWords));
  constexpr size_t kGidWord =
#define ICEDEM_COUNT(name) +1
      0 ICEDEM_PARTICLE_REALS(ICEDEM_COUNT);
#undef ICEDEM_COUNT
  std::sort(rec.begin(), rec.end(), [](const std::vector<double>& a, const std::vector<double>& b) {
    return intFromWord(a[kGidWord]) < intFromWord(b[kGidWord]);
  });
  return rec;
}

bool sameBits(const HistorySample& a, const HistorySample& b) {
  const double x[] = {a.time,   a.force_x, a.force_y,      a.moment_z,
                      a.pile_x, a.pile_vx, a.pile_rotation};
  const double y[] = {b.time,   b.force_x, b.force_y,      b.moment_z,
                      b.pile_x, b.pile_vx, b.pile_rotation};
  return std::memcmp(x, y, sizeof x) == 0 && a.bond_failures_total == b.bond_failures_total &&
         a.pile_contacts == b.pile_contacts;
}

}  // namespace

TEST(Checkpoint, EveryStateFieldRoundTripsBitForBit) {
  const Communicator comm = Communicator::world();
  const std::string dir = workDir(comm);
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(tinyCase(), comm, ro);
  sim.setup();
  for (int k = 0; k < 1800; ++k) sim.step();  // in contact with the pile, bonds broken
  ASSERT_GT(sim.failuresTotal(), 0);
  CheckpointWriter w(dir, 2, comm);
  const std::string path = w.write(sim);
  EXPECT_EQ(path, dir + "/" + CheckpointWriter::fileName(1800));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  const CheckpointInfo info = readCheckpointInfo(path, comm);
  EXPECT_EQ(info.format_version, kCheckpointFormatVersion);
  EXPECT_EQ(info.step, 1800);
  EXPECT_EQ(info.time, sim.time());
  EXPECT_EQ(info.failures_total, sim.failuresTotal());
  EXPECT_EQ(info.failures_since_sample, sim.failuresSinceSample());
  EXPECT_EQ(info.rank_count, comm.size());
  EXPECT_EQ(info.particles, sim.lattice().count());
  EXPECT_EQ(info.config_hash, configHash(sim.config()));
  EXPECT_EQ(info.pile_state, sim.pile().pack());
  EXPECT_EQ(info.cuts, sim.decomposition().cuts());
  EXPECT_NO_THROW(checkCheckpointFits(info, sim.config(), sim.lattice().count(), false));

  ParticleStore back;
  readCheckpointParticles(info, comm, back);
  // A contiguous gid block per rank.
  const int64_t N = info.particles;
  EXPECT_EQ(back.nOwned(), N * (comm.rank() + 1) / comm.size() - N * comm.rank() / comm.size());
  const auto a = gatherRecords(comm, sim.particles().host());
  const auto b = gatherRecords(comm, back);
  if (comm.isRoot()) {
    ASSERT_EQ(a.size(), static_cast<size_t>(N));
    ASSERT_EQ(b.size(), a.size());
    size_t differ = 0;
    for (size_t k = 0; k < a.size(); ++k)
      differ += std::memcmp(a[k].data(), b[k].data(), kParticleRecordWords * sizeof(double)) != 0;
    EXPECT_EQ(differ, 0u) << "particles whose state differs after the round trip";
  }
}

TEST(Checkpoint, RestoredRunContinuesExactly) {
  const Communicator comm = Communicator::world();
  const std::string dir = workDir(comm);
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation ref(tinyCase(), comm, ro);
  ref.setup();
  for (int k = 0; k < 1500; ++k) ref.step();
  CheckpointWriter w(dir, 1, comm);
  const std::string path = w.write(ref);

  Simulation again(tinyCase(), comm, ro);
  restoreCheckpoint(again, readCheckpointInfo(path, comm));
  again.setup();
  EXPECT_EQ(again.stepIndex(), 1500);
  int mismatches = 0;
  for (int k = 0; k < 400; ++k) {
    ref.step();
    again.step();
    // sample()'s counts are those of the last collection (each history
    // sample's): collected every step here to compare every step.
    ref.collectCounts();
    again.collectCounts();
    mismatches += !sameBits(ref.sample(), again.sample());
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(ref.failuresTotal(), again.failuresTotal());
  EXPECT_GT(ref.sample().pile_contacts + ref.failuresTotal(), 0);
}

TEST(Checkpoint, KeepsTheLastCheckpointsOnly) {
  const Communicator comm = Communicator::world();
  const std::string dir = workDir(comm);
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(tinyCase(), comm, ro);
  sim.setup();
  if (comm.isRoot()) {  // a write a killed run left behind
    std::FILE* f = std::fopen((dir + "/" + CheckpointWriter::fileName(7) + ".tmp").c_str(), "w");
    std::fclose(f);
  }
  comm.barrier();
  CheckpointWriter w(dir, 2, comm);
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + CheckpointWriter::fileName(7) + ".tmp"));
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 10; ++k) sim.step();
    w.write(sim);
  }
  const std::vector<std::string> all = listCheckpoints(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0], dir + "/" + CheckpointWriter::fileName(30));
  EXPECT_EQ(all[1], dir + "/" + CheckpointWriter::fileName(40));
  EXPECT_EQ(resolveCheckpointPath(dir), all[1]);
  // A run continuing from step 30 replaces what came after it.
  CheckpointWriter from30(dir, 2, comm, 30);
  if (comm.isRoot()) {
    EXPECT_EQ(from30.removedLater(), 1);
  }
  EXPECT_EQ(listCheckpoints(dir), std::vector<std::string>{all[0]});
}

TEST(Checkpoint, HashIgnoresOnlyWhatMayDifferOnRestart) {
  const Config c = tinyCase();
  Config d = c;
  d.time.end_time = 7.0;
  d.output.history_interval = 0.01;
  d.output.checkpoint_steps = 5;
  d.output.snapshot_interval = 0.1;
  d.run.backend = BackendKind::Cuda;
  d.run.cuda_aware_mpi = true;
  d.neighbor.adaptive_skin = !c.neighbor.adaptive_skin;  // rebuild schedule only
  d.run.max_speed_factor = 50.0;                         // the guard stops a run, never changes it
  d.run.max_speed_floor = 0.0;
  EXPECT_EQ(configHash(c), configHash(d));
  Config e = c;
  e.ice.speed = 0.9;
  EXPECT_NE(configHash(c), configHash(e));
  Config f = c;
  f.time.dt = 1e-5;
  EXPECT_NE(configHash(c), configHash(f));
  EXPECT_EQ(hashHex(0x1234abcdULL), "000000001234abcd");
  // The restart's test: today's hash, whatever the guard (a checkpoint of the
  // binaries e012c23-2e2e88f, whose hash took the guard in, was checked by
  // hand against a checkpoint that 2e2e88f refused: docs/output-format.md)
  EXPECT_TRUE(configHashMatches(configHash(d), c));
  EXPECT_FALSE(configHashMatches(configHash(e), c));
  EXPECT_FALSE(configHashMatches(configHash(f), c));
}

TEST(Checkpoint, RefusesOtherCaseAndMissingFile) {
  const Communicator comm = Communicator::world();
  const std::string dir = workDir(comm);
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(tinyCase(), comm, ro);
  sim.setup();
  CheckpointWriter w(dir, 1, comm);
  const CheckpointInfo info = readCheckpointInfo(w.write(sim), comm);
  Config other = tinyCase();
  other.ice.speed = 0.9;
  try {
    checkCheckpointFits(info, other, sim.lattice().count(), false);
    ADD_FAILURE() << "another case was accepted";
  } catch (const CheckpointError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(hashHex(info.config_hash)), std::string::npos) << m;
    EXPECT_NE(m.find(hashHex(configHash(other))), std::string::npos) << m;
    EXPECT_NE(m.find("--force"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(checkCheckpointFits(info, other, sim.lattice().count(), true));
  EXPECT_THROW(checkCheckpointFits(info, other, sim.lattice().count() + 1, true), CheckpointError);
  EXPECT_THROW(readCheckpointInfo(dir + "/none.h5", comm), CheckpointError);
  if (comm.isRoot()) std::filesystem::create_directories(dir + "/empty");
  comm.barrier();
  EXPECT_THROW(resolveCheckpointPath(dir + "/empty"), CheckpointError);
}
