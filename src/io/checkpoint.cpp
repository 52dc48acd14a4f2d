#include "icedem/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <regex>
#include <sstream>

#include "checkpoint_hdf5.hpp"
#include "checksum.hpp"
#include "icedem/io/output_error.hpp"
#include "icedem/simulation.hpp"
#include "space_reserve.hpp"

namespace icedem {

namespace fs = std::filesystem;

namespace {

hid_t fileType(const std::vector<double>&) { return H5T_IEEE_F64LE; }
hid_t fileType(const std::vector<int64_t>&) { return H5T_STD_I64LE; }
hid_t fileType(const std::vector<int32_t>&) { return H5T_STD_I32LE; }
hid_t memType(const std::vector<double>&) { return H5T_NATIVE_DOUBLE; }
hid_t memType(const std::vector<int64_t>&) { return H5T_NATIVE_INT64; }
hid_t memType(const std::vector<int32_t>&) { return H5T_NATIVE_INT32; }

/// Every state field of a particle, with its values per particle (0: one,
/// a 1-D dataset; else a 2-D dataset of that many slots). Names are the
/// ParticleStore members'.
template <class Store, class F>
void forEachStateField(Store& s, F&& f) {
#define ICEDEM_ARRAY(name, T, empty, slots, rows) \
  f(#name, s.name, hsize_t{(slots) == 1 ? 0u : static_cast<unsigned>(slots)});
  ICEDEM_STATE_ARRAYS
#undef ICEDEM_ARRAY
}

const char* kParticlesGroup = "particles";
const char* kPileDataset = "pile_state";
const char* kCutsDataset = "decomposition_cuts";
const char* kFeedDataset = "feed_state";
constexpr size_t kFeedWords = 5;

std::vector<double> packFeed(const FeedState& f) {
  return {f.shift, static_cast<double>(f.columns_fed), static_cast<double>(f.fed),
          static_cast<double>(f.removed), static_cast<double>(f.particles)};
}

FeedState unpackFeed(const std::vector<double>& v) {
  FeedState f;
  f.shift = v[0];
  f.columns_fed = static_cast<int64_t>(v[1]);
  f.fed = static_cast<int64_t>(v[2]);
  f.removed = static_cast<int64_t>(v[3]);
  f.particles = static_cast<int64_t>(v[4]);
  return f;
}

uint64_t fnv1a64(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string dimsText(const std::vector<hsize_t>& d) {
  std::ostringstream os;
  os << "[";
  for (size_t k = 0; k < d.size(); ++k) os << (k ? ", " : "") << d[k];
  os << "]";
  return os.str();
}

const char* kChecksumAttr = "checksum";

/// The header's checksum: the scalar facts a restart takes from the root
/// attributes, then the configuration text (docs/output-format.md).
uint64_t headerChecksum(const CheckpointInfo& i) {
  uint64_t w[10];
  std::memcpy(&w[0], &i.step, 8);
  std::memcpy(&w[1], &i.time, 8);
  std::memcpy(&w[2], &i.time_step, 8);
  std::memcpy(&w[3], &i.failures_total, 8);
  std::memcpy(&w[4], &i.failures_since_sample, 8);
  std::memcpy(&w[5], &i.rank_count, 8);
  std::memcpy(&w[6], &i.particles, 8);
  std::memcpy(&w[7], &i.config_hash, 8);
  std::memcpy(&w[8], &i.failures_shear_total, 8);
  std::memcpy(&w[9], &i.failures_instant_total, 8);
  std::string bytes(reinterpret_cast<const char*>(w), sizeof w);
  bytes += i.config;
  return checksum::row(0, bytes.data(), bytes.size());
}

/// A small dataset's checksum: its values as one row of gid 0.
uint64_t valuesChecksum(const std::vector<double>& v) {
  return checksum::row(0, v.data(), v.size() * sizeof(double));
}

/// Bytes of one particle's row over every state dataset (1,988 now).
double rowBytes() {
  ParticleStore none;
  double b = 0.0;
  forEachStateField(none, [&](const char*, auto& v, hsize_t width) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    b += static_cast<double>(sizeof(T)) * static_cast<double>(width ? width : 1);
  });
  return b;
}

std::string megabytes(double b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  return buf;
}

/// Rank 0's checks of a checkpoint file with the serial driver; "" if usable.
std::string inspect(const std::string& path, CheckpointInfo& info) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return "no such file";
  if (!fs::is_regular_file(path, ec)) return "not a file";
  h5::Handle f = h5::openSerial(path);
  if (!f.valid()) return "not a readable HDF5 file (truncated or corrupt)";
  const hid_t r = f.get();
  if (!h5::readInt64Attr(r, "format_version", info.format_version))
    return "not an icedem checkpoint (no format_version attribute)";
  h5::readStringAttr(r, "icedem_version", info.icedem_version);
  if (info.format_version < kCheckpointOldestReadable ||
      info.format_version > kCheckpointFormatVersion) {
    std::ostringstream os;
    os << "checkpoint format version " << info.format_version << " (icedem "
       << (info.icedem_version.empty() ? "?" : info.icedem_version) << "); this icedem ("
       << ICEDEM_VERSION << ") reads format versions " << kCheckpointOldestReadable << " to "
       << kCheckpointFormatVersion;
    return os.str();
  }
  info.checksummed = info.format_version >= 2;
  struct {
    const char* name;
    bool ok;
  } attrs[] = {
      {"step", h5::readInt64Attr(r, "step", info.step)},
      {"time", h5::readDoubleAttr(r, "time", info.time)},
      {"failures_total", h5::readInt64Attr(r, "failures_total", info.failures_total)},
      {"failures_since_sample",
       h5::readInt64Attr(r, "failures_since_sample", info.failures_since_sample)},
      {"rank_count", h5::readInt64Attr(r, "rank_count", info.rank_count)},
      {"particles", h5::readInt64Attr(r, "particles", info.particles)},
      {"config", h5::readStringAttr(r, "config", info.config)},
      {"config_hash", h5::readUint64Attr(r, "config_hash", info.config_hash)},
  };
  for (const auto& a : attrs)
    if (!a.ok) return std::string("missing or unreadable attribute '") + a.name + "'";
  if (!h5::readDoubleAttr(r, "time_step", info.time_step)) info.time_step = 0.0;
  // The failure totals by cause (format 2): 0 in older files.
  if (!h5::readInt64Attr(r, "failures_shear_total", info.failures_shear_total))
    info.failures_shear_total = 0;
  if (!h5::readInt64Attr(r, "failures_instant_total", info.failures_instant_total))
    info.failures_instant_total = 0;
  if (info.checksummed) {
    uint64_t stored = 0;
    if (!h5::readUint64Attr(r, "header_checksum", stored))
      return "missing or unreadable attribute 'header_checksum'";
    if (stored != headerChecksum(info))
      return "corrupt: the header (step, time, counters or configuration) does not match its "
             "checksum";
  }
  if (info.particles <= 0 || info.step < 0 || info.rank_count <= 0)
    return "corrupt header (particles, step or rank_count out of range)";
  h5::Handle g(H5Gopen2(r, kParticlesGroup, H5P_DEFAULT));
  if (!g.valid()) return std::string("missing group /") + kParticlesGroup;
  std::string err;
  ParticleStore none;
  const hsize_t n = static_cast<hsize_t>(info.particles);
  forEachStateField(none, [&](const char* name, auto&, hsize_t width) {
    if (!err.empty()) return;
    const std::vector<hsize_t> d = h5::datasetDims(g.get(), name);
    const std::vector<hsize_t> want =
        width ? std::vector<hsize_t>{n, width} : std::vector<hsize_t>{n};
    if (d.empty()) {
      err = std::string("missing dataset /") + kParticlesGroup + "/" + name;
    } else if (d != want) {
      err = std::string("dataset /") + kParticlesGroup + "/" + name + " has dimensions " +
            dimsText(d) + ", expected " + dimsText(want);
    } else if (info.checksummed) {
      uint64_t sum = 0;
      h5::Handle ds(H5Dopen2(g.get(), name, H5P_DEFAULT));
      if (!ds.valid() || !h5::readUint64Attr(ds.get(), kChecksumAttr, sum))
        err = std::string("missing checksum of dataset /") + kParticlesGroup + "/" + name;
      info.checksums.push_back(sum);
    }
  });
  if (!err.empty()) return err;
  // The small datasets are read here whole: verified here.
  auto small = [&](const char* name, std::vector<double>& out) -> std::string {
    if (!h5::readSmall(r, name, out)) return std::string("missing dataset /") + name;
    if (!info.checksummed) return "";
    uint64_t sum = 0;
    h5::Handle ds(H5Dopen2(r, name, H5P_DEFAULT));
    if (!ds.valid() || !h5::readUint64Attr(ds.get(), kChecksumAttr, sum))
      return std::string("missing checksum of dataset /") + name;
    if (sum != valuesChecksum(out))
      return std::string("corrupt: dataset /") + name + " does not match its checksum";
    return "";
  };
  err = small(kPileDataset, info.pile_state);
  if (!err.empty()) return err;
  if (info.pile_state.size() != 15)
    return std::string("dataset /") + kPileDataset + " must hold 15 values";
  err = small(kCutsDataset, info.cuts);
  if (!err.empty()) return err;
  if (static_cast<int64_t>(info.cuts.size()) != info.rank_count + 1)
    return std::string("dataset /") + kCutsDataset + " must hold rank_count + 1 values";
  info.feed_state.clear();
  if (H5Lexists(r, kFeedDataset, H5P_DEFAULT) > 0) {
    err = small(kFeedDataset, info.feed_state);
    if (!err.empty()) return err;
    if (info.feed_state.size() != kFeedWords)
      return std::string("dataset /") + kFeedDataset + " must hold 5 values";
  }
  return "";
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw CheckpointError("cannot restart from " + path + ": " + why);
}

/// Removes the TOML line `line` (a key that did not exist when older
/// checkpoints were written) from `text`, so the text hashes as then.
void eraseLine(std::string& text, const std::string& line) {
  const std::string l = "\n" + line + "\n";
  const size_t at = text.find(l);
  if (at != std::string::npos) text.erase(at, l.size() - 1);
}

/// configHash's text and hash; `guard_as_default` false gives the hash of
/// the binaries e012c23 to 2e2e88f (the guard's keys as given, the floor's
/// line in the text).
uint64_t hashOfCase(const Config& c, bool guard_as_default) {
  Config n = c;
  n.time.end_time = 0.0;
  n.output = OutputConfig{};
  n.run.backend = BackendKind::Cpu;
  n.run.cuda_aware_mpi = false;
  n.neighbor.adaptive_skin = true;  // changes when lists are rebuilt, never the results
  // The run-time guard stops a run, it never changes a result: a run
  // continued with another limit is the same case. Its keys hash as their
  // defaults, and the floor's line (added in e012c23) is left out, so the
  // checkpoints written before it existed still continue.
  if (guard_as_default) {
    const Config defaults{};
    n.run.max_speed_factor = defaults.run.max_speed_factor;
    n.run.max_speed_floor = defaults.run.max_speed_floor;
  }
  std::string text = toTomlString(n);
  if (guard_as_default) eraseLine(text, "max_speed_floor = -1.0");
  // A case without feed hashes as before the feed's keys existed, so the
  // checkpoints of earlier runs still continue (physics.md §10).
  if (!n.ice.feed)
    for (const char* line : {"feed = false", "clear_downstream = -1.0", "clear_fragment_size = 10",
                             "clear_fragment_distance = -1.0"})
      eraseLine(text, line);
  return fnv1a64(text);
}

}  // namespace

uint64_t configHash(const Config& c) { return hashOfCase(c, true); }

bool configHashMatches(uint64_t stored, const Config& c) {
  return stored == configHash(c) || stored == hashOfCase(c, false);
}

std::string hashHex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// ---------------------------------------------------------------------------
// Writing

CheckpointWriter::CheckpointWriter(std::string dir, int keep, const Communicator& comm,
                                   int64_t current_step)
    : m_dir(std::move(dir)), m_keep(keep), m_comm(comm) {
  m_comm.barrier();  // no rank still reads the folder rank 0 is about to clean
  if (m_comm.isRoot()) {
    fs::create_directories(m_dir);
    // A .tmp is a write that never finished (a killed run): never a checkpoint.
    for (const auto& e : fs::directory_iterator(m_dir)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0 &&
          name.rfind("ckpt_", 0) == 0)
        fs::remove(e.path());
    }
    for (const std::string& p : listCheckpoints(m_dir)) {
      const std::string name = fs::path(p).filename().string();
      if (std::stoll(name.substr(5, 12)) > current_step) {
        fs::remove(p);
        ++m_removed_later;
      }
    }
  }
  m_comm.barrier();
}

std::string CheckpointWriter::fileName(int64_t step) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "ckpt_%012lld.h5", static_cast<long long>(step));
  return buf;
}

bool CheckpointWriter::isFileName(const std::string& name) {
  static const std::regex pattern("ckpt_[0-9]{12}\\.h5");
  return std::regex_match(name, pattern);
}

double checkpointBytes(int64_t particles) {
  // HDF5's metadata (41 datasets, their attributes, the configuration) and
  // the small datasets take well under a megabyte.
  return rowBytes() * static_cast<double>(particles) + 1.0e6;
}

std::string CheckpointWriter::write(Simulation& sim) {
  const double t0 = Communicator::wtime();
  // The failure totals of the checkpoint are those of this step (the
  // backends tally counts between history samples).
  sim.collectCounts();
  ParticleSystem& ps = sim.particles();
  ps.syncToHost();
  ParticleStore& h = ps.host();
  const int n = h.nOwned();
  const int64_t total = sim.particleCount();
  if (m_comm.sumAll(static_cast<int64_t>(n)) != total)
    throw std::runtime_error("checkpoint: the ranks do not hold every particle exactly once");
  std::vector<int32_t> order;
  std::vector<int64_t> gids;
  h5::ownedInGidOrder(h, order, gids);
  const std::vector<int64_t> rows = h5::liveRows(gids, sim.feed() == nullptr, m_comm);
  const std::vector<h5::RowRun> runs = h5::rowRuns(rows);

  // Every history sample up to this step is on disk before the checkpoint exists.
  sim.flushHistory();

  const std::string final_path = m_dir + "/" + fileName(sim.stepIndex());
  const std::string tmp = final_path + ".tmp";
  // Room first (rank 0 looks, all get the verdict): a write that would fill
  // the disk is not begun.
  std::string err;
  if (m_comm.isRoot()) {
    const double need = checkpointBytes(total), free = freeBytes(m_dir);
    if (free >= 0.0 && free < need)
      err = "no room for the checkpoint " + final_path + ": it needs " + megabytes(need) + ", " +
            megabytes(free) + " are free there";
  }
  m_comm.broadcast(err, 0);
  if (!err.empty()) throw OutputError(err);
  // Room for the close, whatever fills the disk meanwhile (space_reserve.hpp).
  SpaceReserve reserve;
  if (m_comm.isRoot()) {
    char name[48];
    std::snprintf(name, sizeof name, "/ckpt_%012lld.reserve.tmp",
                  static_cast<long long>(sim.stepIndex()));
    reserve = SpaceReserve(m_dir + name);
  }

  h5::AgreedSteps steps(m_comm);
  {
    h5::Handle f, g;
    steps.step([&] { f = h5::createParallel(tmp); });
    steps.step([&] {
      const hid_t r = f.get();
      const Config& c = sim.config();
      CheckpointInfo head;
      head.step = sim.stepIndex();
      head.time = sim.time();
      head.time_step = sim.model().dt;
      head.failures_total = sim.failuresTotal();
      head.failures_since_sample = sim.failuresSinceSample();
      head.failures_shear_total = sim.failuresShearTotal();
      head.failures_instant_total = sim.failuresInstantTotal();
      head.rank_count = m_comm.size();
      head.particles = total;
      head.config = toTomlString(c);
      head.config_hash = configHash(c);
      h5::int64Attr(r, "format_version", kCheckpointFormatVersion);
      h5::stringAttr(r, "icedem_version", ICEDEM_VERSION);
      h5::stringAttr(r, "case_name", c.case_.name);
      h5::int64Attr(r, "step", head.step);
      h5::doubleAttr(r, "time", head.time);
      h5::doubleAttr(r, "time_step", head.time_step);
      h5::int64Attr(r, "failures_total", head.failures_total);
      h5::int64Attr(r, "failures_since_sample", head.failures_since_sample);
      h5::int64Attr(r, "failures_shear_total", head.failures_shear_total);
      h5::int64Attr(r, "failures_instant_total", head.failures_instant_total);
      h5::int64Attr(r, "rank_count", head.rank_count);
      h5::int64Attr(r, "particles", head.particles);
      h5::stringAttr(r, "config", head.config);
      h5::uint64Attr(r, "config_hash", head.config_hash);
      h5::uint64Attr(r, "header_checksum", headerChecksum(head));
      g = h5::Handle(H5Gcreate2(r, kParticlesGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      if (!g.valid()) throw std::runtime_error("cannot create /particles: " + h5::errorText());
    });
    std::vector<const char*> names;
    std::vector<uint64_t> sums;
    std::vector<char> buf;
    forEachStateField(h, [&](const char* name, auto& v, hsize_t width) {
      if (steps.failed()) return;
      using T = typename std::decay_t<decltype(v)>::value_type;
      const size_t w = width ? static_cast<size_t>(width) : 1;
      buf.resize(static_cast<size_t>(n) * w * sizeof(T));
      T* out = reinterpret_cast<T*>(buf.data());
      uint64_t sum = 0;
      for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
        const size_t i = static_cast<size_t>(order[k]);
        for (size_t s = 0; s < w; ++s) out[k * w + s] = v[i * w + s];
        sum += checksum::row(rows[k], out + k * w, w * sizeof(T));
      }
      names.push_back(name);
      sums.push_back(sum);
      steps.step([&] {
        h5::writeRows(g.get(), name, fileType(v), memType(v), static_cast<hsize_t>(total), width,
                      runs, out);
      });
      h5::testDelay();
    });
    steps.step([&] {
      const hid_t r = f.get();
      const std::vector<double> pile = sim.pile().pack(), cuts = sim.decomposition().cuts();
      h5::writeSmall(r, kPileDataset, pile, m_comm.isRoot());
      h5::writeSmall(r, kCutsDataset, cuts, m_comm.isRoot());
      for (const auto& [name, values] :
           {std::make_pair(kPileDataset, &pile), std::make_pair(kCutsDataset, &cuts)}) {
        h5::Handle d(H5Dopen2(r, name, H5P_DEFAULT));
        h5::uint64Attr(d.get(), kChecksumAttr, valuesChecksum(*values));
      }
      if (sim.feed()) {
        const std::vector<double> feed = packFeed(sim.feed()->state());
        h5::writeSmall(r, kFeedDataset, feed, m_comm.isRoot());
        h5::Handle d(H5Dopen2(r, kFeedDataset, H5P_DEFAULT));
        h5::uint64Attr(d.get(), kChecksumAttr, valuesChecksum(feed));
      }
    });
    if (!steps.failed()) {
      const std::vector<uint64_t> all = checksum::sumAll(sums, m_comm);
      steps.step([&] {
        for (size_t k = 0; k < names.size(); ++k) {
          h5::Handle d(H5Dopen2(g.get(), names[k], H5P_DEFAULT));
          if (!d.valid()) throw std::runtime_error(std::string("cannot reopen ") + names[k]);
          h5::uint64Attr(d.get(), kChecksumAttr, all[k]);
        }
      });
    }
    g.reset();
    // The collective close writes the metadata: a full disk may show only
    // here, and a failed close is fatal to HDF5. The reserve makes room.
    reserve.release();
    const bool closed = f.close();
    steps.check(closed, closed ? std::string() : "closing the file: " + h5::errorText());
  }
  double bytes = 0.0;
  if (steps.failed()) {
    std::string why = steps.firstError();
    if (m_comm.isRoot()) {
      std::error_code ec;
      fs::remove(tmp, ec);
      const double free = freeBytes(m_dir);
      if (free >= 0.0 && free < checkpointBytes(total))
        why += " (the disk is full: " + megabytes(free) + " free after removing the partial file)";
    }
    m_comm.broadcast(why, 0);
    throw OutputError("cannot write the checkpoint " + final_path + ": " + why +
                      "; earlier checkpoints are kept");
  }
  if (m_comm.isRoot()) {
    // On disk before it gets its final name (a node crash after the rename
    // must not leave a named, incomplete file).
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    if (fd >= 0) {
      if (::fsync(fd) != 0) err = "cannot sync " + tmp + ": " + std::strerror(errno);
      ::close(fd);
    }
    std::error_code ec;
    bytes = static_cast<double>(fs::file_size(tmp, ec));
    if (err.empty()) fs::rename(tmp, final_path, ec);
    if (!err.empty() || ec) {
      if (err.empty()) err = "cannot rename " + tmp + ": " + ec.message();
      fs::remove(tmp, ec);
    } else if (m_keep > 0) {
      std::vector<std::string> all = listCheckpoints(m_dir);
      for (size_t k = 0; k + static_cast<size_t>(m_keep) < all.size(); ++k) fs::remove(all[k], ec);
    }
  }
  m_comm.broadcast(err, 0);
  if (!err.empty()) throw OutputError("checkpoint: " + err + "; earlier checkpoints are kept");
  ++m_written;
  m_last_step = sim.stepIndex();
  m_last_bytes = bytes;
  m_last_seconds = Communicator::wtime() - t0;
  m_seconds += m_last_seconds;
  return final_path;
}

std::vector<std::string> listCheckpoints(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec) && CheckpointWriter::isFileName(name))
      out.push_back(e.path().string());
  }
  // Fixed-width step numbers: name order is step order.
  std::sort(out.begin(), out.end());
  return out;
}

std::string resolveCheckpointPath(const std::string& p) {
  std::error_code ec;
  if (!fs::is_directory(p, ec)) return p;
  for (const std::string& d : {p + "/checkpoints", p}) {
    const std::vector<std::string> all = listCheckpoints(d);
    if (!all.empty()) return all.back();
  }
  throw CheckpointError("cannot restart from " + p +
                        ": no complete checkpoint (ckpt_<step>.h5) in it");
}

std::vector<std::string> checkpointCandidates(const std::string& p, bool* named_file) {
  std::error_code ec;
  *named_file = !fs::is_directory(p, ec);
  if (*named_file) return {p};
  for (const std::string& d : {p + "/checkpoints", p}) {
    std::vector<std::string> all = listCheckpoints(d);
    std::reverse(all.begin(), all.end());
    if (!all.empty()) return all;
  }
  throw CheckpointError("cannot restart from " + p +
                        ": no complete checkpoint (ckpt_<step>.h5) in it");
}

// ---------------------------------------------------------------------------
// Reading

CheckpointInfo readCheckpointInfo(const std::string& path, const Communicator& comm) {
  CheckpointInfo info;
  info.path = path;
  std::string err;
  if (comm.isRoot()) {
    try {
      err = inspect(path, info);
    } catch (const std::exception& e) {
      err = e.what();
    }
  }
  comm.broadcast(err, 0);
  if (!err.empty()) refuse(path, err);
  std::vector<double> num = {static_cast<double>(info.format_version),
                             static_cast<double>(info.step),
                             info.time,
                             static_cast<double>(info.failures_total),
                             static_cast<double>(info.failures_since_sample),
                             static_cast<double>(info.rank_count),
                             static_cast<double>(info.particles),
                             info.time_step,
                             info.checksummed ? 1.0 : 0.0,
                             static_cast<double>(info.failures_shear_total),
                             static_cast<double>(info.failures_instant_total)};
  comm.broadcast(num, 0);
  std::string hash = hashHex(info.config_hash);
  comm.broadcast(hash, 0);
  std::string sums;
  for (uint64_t v : info.checksums) sums += hashHex(v) + " ";
  comm.broadcast(sums, 0);
  comm.broadcast(info.config, 0);
  comm.broadcast(info.icedem_version, 0);
  comm.broadcast(info.pile_state, 0);
  comm.broadcast(info.cuts, 0);
  comm.broadcast(info.feed_state, 0);
  info.format_version = static_cast<int64_t>(num[0]);
  info.step = static_cast<int64_t>(num[1]);
  info.time = num[2];
  info.failures_total = static_cast<int64_t>(num[3]);
  info.failures_since_sample = static_cast<int64_t>(num[4]);
  info.rank_count = static_cast<int64_t>(num[5]);
  info.particles = static_cast<int64_t>(num[6]);
  info.time_step = num[7];
  info.checksummed = num[8] != 0.0;
  info.failures_shear_total = static_cast<int64_t>(num[9]);
  info.failures_instant_total = static_cast<int64_t>(num[10]);
  info.config_hash = std::stoull(hash, nullptr, 16);
  info.checksums.clear();
  std::istringstream is(sums);
  for (std::string w; is >> w;) info.checksums.push_back(std::stoull(w, nullptr, 16));
  return info;
}

void checkCheckpointFits(const CheckpointInfo& info, const Config& c, int64_t particles,
                         bool force) {
  if (info.feed_state.empty() && info.particles != particles) {
    std::ostringstream os;
    os << "it holds " << info.particles << " particles, the case's lattice has " << particles;
    refuse(info.path, os.str());
  }
  const uint64_t mine = configHash(c);
  if (!configHashMatches(info.config_hash, c) && !force)
    refuse(info.path, "it was written by another case (configuration hash " +
                          hashHex(info.config_hash) + " in the checkpoint, " + hashHex(mine) +
                          " for this case); --force overrides");
}

void readCheckpointParticles(const CheckpointInfo& info, const Communicator& comm,
                             ParticleStore& store) {
  const int64_t N = info.particles, P = comm.size(), r = comm.rank();
  const int64_t first = N * r / P, last = N * (r + 1) / P;
  const int count = static_cast<int>(last - first);
  store.resize(count, count);
  std::string err;
  std::vector<const char*> names;
  std::vector<uint64_t> sums;
  {
    h5::Handle f = h5::openParallel(info.path);
    // The same on every rank (same file, rank 0 opened it already).
    if (!comm.anyAll(!f.valid())) {
      h5::Handle g(H5Gopen2(f.get(), kParticlesGroup, H5P_DEFAULT));
      forEachStateField(store, [&](const char* name, auto& v, hsize_t width) {
        // Every rank takes part in every read, also after a failure.
        if (!h5::readRows(g.get(), name, memType(v), static_cast<hsize_t>(first),
                          static_cast<hsize_t>(count), width, v.data()) &&
            err.empty())
          err = std::string("cannot read dataset /") + kParticlesGroup + "/" + name +
                " (truncated or corrupt)";
        using T = typename std::decay_t<decltype(v)>::value_type;
        const size_t w = width ? static_cast<size_t>(width) : 1;
        uint64_t sum = 0;
        for (int k = 0; k < count; ++k)
          sum += checksum::row(first + k, v.data() + static_cast<size_t>(k) * w, w * sizeof(T));
        names.push_back(name);
        sums.push_back(sum);
      });
    } else {
      err = "cannot open it with MPI-IO";
    }
  }
  if (info.checksummed && !comm.anyAll(!err.empty())) {
    // Checksums over all ranks' blocks: the same verdict everywhere.
    const std::vector<uint64_t> all = checksum::sumAll(sums, comm);
    for (size_t k = 0; k < all.size() && k < info.checksums.size(); ++k)
      if (all[k] != info.checksums[k]) {
        err = std::string("corrupt: dataset /") + kParticlesGroup + "/" + names[k] +
              " does not match its checksum (its bytes changed after it was written)";
        break;
      }
  }
  // Without feed row k holds gid k; with it the gids ascend (with gaps).
  const bool dense = info.feed_state.empty();
  if (err.empty())
    for (int k = 0; k < count; ++k)
      if (dense ? store.gid[static_cast<size_t>(k)] != first + k
                : (store.gid[static_cast<size_t>(k)] < 0 ||
                   (k > 0 &&
                    store.gid[static_cast<size_t>(k)] <= store.gid[static_cast<size_t>(k) - 1]))) {
        err = "corrupt: row " + std::to_string(first + k) + " of /particles/gid holds " +
              std::to_string(store.gid[static_cast<size_t>(k)]);
        break;
      }
  if (comm.anyAll(!err.empty()))
    refuse(info.path, err.empty() ? "a read failed on another rank" : err);
}

LoadedCheckpoint loadCheckpoint(const std::string& path, const Communicator& comm) {
  LoadedCheckpoint ck;
  ck.info = readCheckpointInfo(path, comm);
  readCheckpointParticles(ck.info, comm, ck.particles);
  return ck;
}

void restoreCheckpoint(Simulation& sim, LoadedCheckpoint& ck, int64_t step) {
  sim.particles().host() = std::move(ck.particles);
  std::vector<double> cuts;
  if (ck.info.rank_count == sim.comm().size()) cuts = ck.info.cuts;
  sim.restoreState(step, ck.info.failures_total, ck.info.failures_since_sample, ck.info.pile_state,
                   cuts);
  sim.restoreFailureCauses(ck.info.failures_shear_total, ck.info.failures_instant_total);
  if (!ck.info.feed_state.empty()) sim.restoreFeed(unpackFeed(ck.info.feed_state));
}

void restoreCheckpoint(Simulation& sim, const CheckpointInfo& info) {
  readCheckpointParticles(info, sim.comm(), sim.particles().host());
  // The cuts only matter when the rank count is the same; setup() re-cuts.
  std::vector<double> cuts;
  if (info.rank_count == sim.comm().size()) cuts = info.cuts;
  sim.restoreState(info.step, info.failures_total, info.failures_since_sample, info.pile_state,
                   cuts);
  sim.restoreFailureCauses(info.failures_shear_total, info.failures_instant_total);
  if (!info.feed_state.empty()) sim.restoreFeed(unpackFeed(info.feed_state));
}

}  // namespace icedem
