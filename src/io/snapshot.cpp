#include "icedem/io/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>
#include <stdexcept>

#include "checkpoint_hdf5.hpp"
#include "icedem/io/output_error.hpp"
#include "icedem/physics/bond_state.hpp"
#include "icedem/simulation.hpp"
#include "space_reserve.hpp"

namespace icedem {

namespace fs = std::filesystem;

namespace {

/// One field of the snapshot and how the index describes it.
struct FieldDesc {
  const char* name;
  int width;              ///< 0: scalar, 3: vector
  const char* xdmf_type;  ///< NumberType
  int precision;          ///< bytes
};
const FieldDesc kFields[] = {
    {"position", 3, "Float", 4},    {"velocity", 3, "Float", 4},      {"intact_bonds", 0, "Int", 4},
    {"mean_damage", 0, "Float", 4}, {"contact_force", 0, "Float", 4}, {"gid", 0, "Int", 8},
    {"boundary", 0, "Int", 4},
};

std::string fmtTime(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", t);
  return buf;
}

}  // namespace

std::string SnapshotWriter::fileName(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snap_%06lld.h5", static_cast<long long>(index));
  return buf;
}

bool SnapshotWriter::isFileName(const std::string& name, int64_t* index) {
  static const std::regex pattern("snap_([0-9]{6,})\\.h5");
  std::smatch m;
  if (!std::regex_match(name, m, pattern)) return false;
  if (index) *index = std::stoll(m[1].str());
  return true;
}

SnapshotWriter::SnapshotWriter(std::string out_dir, const Simulation& sim)
    : m_out(std::move(out_dir)), m_dir(m_out + "/snapshots"), m_comm(sim.comm()) {
  const double interval = sim.config().output.snapshot_interval;
  m_every = std::max<int64_t>(1, std::llround(interval / sim.model().dt));
  if (m_comm.isRoot()) {
    fs::create_directories(m_dir);
    const double now = sim.time(), tol = 0.25 * static_cast<double>(m_every) * sim.model().dt;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(m_dir)) {
      const std::string name = e.path().filename().string();
      int64_t index = 0;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) {
        fs::remove(e.path(), ec);
        continue;
      }
      if (!isFileName(name, &index)) continue;
      // Keep what the series had up to now; a killed run's later snapshots go.
      h5::Handle f = h5::openSerial(e.path().string());
      double t = 0.0;
      int64_t n = 0;
      const bool ok = f.valid() && h5::readDoubleAttr(f.get(), "time", t) &&
                      h5::readInt64Attr(f.get(), "particles", n);
      const bool vertex = ok && H5Lexists(f.get(), "vertex", H5P_DEFAULT) > 0;
      f.reset();
      if (!ok || t > now + tol) {
        fs::remove(e.path(), ec);
        continue;
      }
      m_entries.push_back({index, t, n, vertex});
    }
    std::sort(m_entries.begin(), m_entries.end(),
              [](const Entry& a, const Entry& b) { return a.index < b.index; });
    writeIndex();
  }
  m_comm.barrier();
}

bool SnapshotWriter::due(const Simulation& sim) const { return sim.stepIndex() % m_every == 0; }

void SnapshotWriter::write(Simulation& sim) {
  const double t0 = Communicator::wtime();
  ParticleSystem& ps = sim.particles();
  ps.syncToHost();
  const ParticleStore& h = ps.host();
  const int n = h.nOwned();
  const int64_t total = sim.particleCount();
  const int64_t index = sim.stepIndex() / m_every;
  std::vector<int32_t> order;
  std::vector<int64_t> gids;
  h5::ownedInGidOrder(h, order, gids);
  // With ice.feed gids have gaps: rows are the live particles in gid order,
  // and /vertex (the row numbers) is the XDMF connectivity.
  const bool dense = sim.feed() == nullptr;
  const std::vector<int64_t> row_of = h5::liveRows(gids, dense, m_comm);
  const std::vector<h5::RowRun> runs = h5::rowRuns(row_of);
  const hsize_t rows = static_cast<hsize_t>(total);

  const std::string path = m_dir + "/" + fileName(index), tmp = path + ".tmp";
  // Room first (rank 0 looks, all get the verdict): 48 bytes a particle.
  std::string err;
  if (m_comm.isRoot()) {
    const double need = 48.0 * static_cast<double>(total) + 1.0e6, free = freeBytes(m_dir);
    if (free >= 0.0 && free < need) {
      char buf[120];
      std::snprintf(buf, sizeof buf, ": it needs %.3g MB, %.3g MB are free there", need / 1e6,
                    free / 1e6);
      err = "no room for the snapshot " + path + buf;
    }
  }
  m_comm.broadcast(err, 0);
  if (!err.empty()) throw OutputError(err);
  // Room for the close (space_reserve.hpp); the writer's .tmp sweep removes a stale one.
  SpaceReserve reserve;
  if (m_comm.isRoot()) reserve = SpaceReserve(path + ".reserve.tmp");
  h5::AgreedSteps steps(m_comm);
  {
    h5::Handle f;
    steps.step([&] { f = h5::createParallel(tmp); });
    if (!steps.failed())
      steps.step([&] {
        const hid_t r = f.get();
        h5::stringAttr(r, "icedem_version", ICEDEM_VERSION);
        h5::stringAttr(r, "case_name", sim.config().case_.name);
        h5::doubleAttr(r, "time", sim.time());
        h5::int64Attr(r, "step", sim.stepIndex());
        h5::int64Attr(r, "index", index);
        h5::int64Attr(r, "particles", total);
        const size_t un = static_cast<size_t>(n);
        std::vector<float> v3(un * 3), v1(un);
        std::vector<int32_t> i1(un);
        auto vec3 = [&](const std::vector<double>& a, const std::vector<double>& b,
                        const std::vector<double>& c) {
          for (size_t k = 0; k < un; ++k) {
            const size_t i = static_cast<size_t>(order[k]);
            v3[3 * k] = static_cast<float>(a[i]);
            v3[3 * k + 1] = static_cast<float>(b[i]);
            v3[3 * k + 2] = static_cast<float>(c[i]);
          }
        };
        vec3(h.x, h.y, h.z);
        h5::writeRows(r, "position", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rows, 3, runs, v3.data());
        vec3(h.vx, h.vy, h.vz);
        h5::writeRows(r, "velocity", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rows, 3, runs, v3.data());
        // Intact bonds, and the mean damage of the particle's bonds (a broken
        // bond counts as damage 1; 0 for a particle that never had a bond).
        for (size_t k = 0; k < un; ++k) {
          const size_t i = static_cast<size_t>(order[k]);
          int intact = 0, bonds = 0;
          double dsum = 0.0;
          for (size_t s = 0; s < static_cast<size_t>(kMaxBonds); ++s) {
            const size_t slot = i * kMaxBonds + s;
            const int32_t st = h.bond_status[slot];
            if (st == kBondIntact) {
              ++intact;
              ++bonds;
              dsum += h.damage[slot];
            } else if (st == kBondBroken) {
              ++bonds;
              dsum += 1.0;
            }
          }
          i1[k] = intact;
          v1[k] = bonds > 0 ? static_cast<float>(dsum / bonds) : 0.0f;
        }
        h5::writeRows(r, "intact_bonds", H5T_STD_I32LE, H5T_NATIVE_INT32, rows, 0, runs, i1.data());
        h5::writeRows(r, "mean_damage", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rows, 0, runs, v1.data());
        for (size_t k = 0; k < un; ++k)
          v1[k] = static_cast<float>(h.contact_force[static_cast<size_t>(order[k])]);
        h5::writeRows(r, "contact_force", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, rows, 0, runs,
                      v1.data());
        h5::writeRows(r, "gid", H5T_STD_I64LE, H5T_NATIVE_INT64, rows, 0, runs, gids.data());
        if (!dense)
          h5::writeRows(r, "vertex", H5T_STD_I64LE, H5T_NATIVE_INT64, rows, 0, runs, row_of.data());
        for (size_t k = 0; k < un; ++k)
          i1[k] = (h.flags[static_cast<size_t>(order[k])] & kFlagBoundary) ? 1 : 0;
        h5::writeRows(r, "boundary", H5T_STD_I32LE, H5T_NATIVE_INT32, rows, 0, runs, i1.data());
      });
    reserve.release();
    const bool closed = f.close();
    steps.check(closed, closed ? std::string() : "closing the file: " + h5::errorText());
  }
  if (steps.failed()) {
    const std::string why = steps.firstError();
    if (m_comm.isRoot()) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
    m_comm.barrier();
    throw OutputError("cannot write the snapshot " + path + ": " + why);
  }
  if (m_comm.isRoot()) {
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
      err = "snapshot: cannot rename " + tmp + ": " + ec.message();
    } else {
      const Entry e{index, sim.time(), total, !dense};
      auto it = std::lower_bound(m_entries.begin(), m_entries.end(), e,
                                 [](const Entry& a, const Entry& b) { return a.index < b.index; });
      if (it != m_entries.end() && it->index == index)
        *it = e;
      else
        m_entries.insert(it, e);
      try {
        writeIndex();
      } catch (const std::exception& x) {
        err = x.what();
      }
    }
  }
  m_comm.broadcast(err, 0);
  if (!err.empty()) throw OutputError(err);
  ++m_written;
  m_seconds += Communicator::wtime() - t0;
}

void SnapshotWriter::writeIndex() const {
  const std::string path = m_out + "/snapshots.xdmf", tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    if (!o) throw std::runtime_error("snapshot: cannot write " + tmp);
    o << "<?xml version=\"1.0\" ?>\n"
         "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         "<Xdmf Version=\"3.0\">\n"
         "  <Domain>\n"
         "    <Grid Name=\"ice\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry& e : m_entries) {
      const std::string file = "snapshots/" + fileName(e.index);
      const std::string n = std::to_string(e.particles);
      const std::string name = fileName(e.index);
      o << "      <Grid Name=\"" << name.substr(0, name.size() - 3) << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << fmtTime(e.time)
        << "\"/>\n"
        // One vertex cell per particle; the connectivity is /gid (= row),
        // or /vertex where gids have gaps (ice.feed).
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\">\n          <DataItem Dimensions=\"" << n
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << file
        << (e.vertex ? ":/vertex" : ":/gid") << "</DataItem>\n"
        << "        </Topology>\n";
      for (const FieldDesc& fd : kFields) {
        const std::string dims = fd.width ? n + " " + std::to_string(fd.width) : n;
        const std::string item = "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" +
                                 fd.xdmf_type + "\" Precision=\"" + std::to_string(fd.precision) +
                                 "\" Format=\"HDF\">" + file + ":/" + fd.name + "</DataItem>";
        if (std::string(fd.name) == "position") {
          o << "        <Geometry GeometryType=\"XYZ\">\n          " << item
            << "\n        </Geometry>\n";
        } else {
          o << "        <Attribute Name=\"" << fd.name << "\" AttributeType=\""
            << (fd.width ? "Vector" : "Scalar") << "\" Center=\"Node\">\n          " << item
            << "\n        </Attribute>\n";
        }
      }
      o << "      </Grid>\n";
    }
    o << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    if (!o) throw std::runtime_error("snapshot: cannot write " + tmp);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("snapshot: cannot rename " + tmp + ": " + ec.message());
}

}  // namespace icedem
