#include "icedem/io/history_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "checkpoint_hdf5.hpp"
#include "icedem/io/output_error.hpp"
#include "space_reserve.hpp"

namespace icedem {

namespace {

struct Column {
  const char* name;
  const char* units;
  bool integer;
};

// The order of /history datasets (docs/output-format.md).
const Column kColumns[] = {
    {"time", "s", false},
    {"force_x", "N", false},
    {"force_y", "N", false},
    {"moment_z", "N m", false},
    {"pile_x", "m", false},
    {"pile_y", "m", false},
    {"pile_rotation", "rad", false},
    {"pile_vx", "m/s", false},
    {"pile_vy", "m/s", false},
    {"pile_omega", "rad/s", false},
    {"ice_speed", "m/s", false},
    {"relative_velocity", "m/s", false},
    {"bond_failures", "1", true},
    {"bond_failures_total", "1", true},
    {"pile_contacts", "1", true},
    {"bond_failures_shear_total", "1", true},
    {"bond_failures_instant_total", "1", true},
    {"particles", "1", true},
    {"particles_fed_total", "1", true},
    {"particles_removed_total", "1", true},
    {"removed_mass_total", "kg", false},
    {"max_element_speed", "m/s", false},
};
constexpr int kNumColumns = sizeof(kColumns) / sizeof(kColumns[0]);
static_assert(kNumColumns == 22, "realColumn / intColumn follow kColumns' order");

double realColumn(const HistorySample& s, int c) {
  const double v[] = {s.time,    s.force_x,    s.force_y,       s.moment_z,
                      s.pile_x,  s.pile_y,     s.pile_rotation, s.pile_vx,
                      s.pile_vy, s.pile_omega, s.ice_speed,     s.relative_velocity};
  if (c < 12) return v[c];
  const double tail[] = {s.removed_mass_total, s.max_element_speed};  // after the 8 counts
  return tail[c - 20];
}
int64_t intColumn(const HistorySample& s, int c) {
  const int64_t v[] = {s.bond_failures,
                       s.bond_failures_total,
                       s.pile_contacts,
                       s.bond_failures_shear_total,
                       s.bond_failures_instant_total,
                       s.particles,
                       s.particles_fed_total,
                       s.particles_removed_total};
  return v[c - 12];
}

void check(herr_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string(what) + ": " + h5::errorText());
}

hid_t checkId(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string(what) + ": " + h5::errorText());
  return id;
}

void stringAttr(hid_t loc, const char* name, const std::string& value) {
  h5::Handle type(checkId(H5Tcopy(H5T_C_S1), name));
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), name);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), name);
  h5::Handle space(checkId(H5Screate(H5S_SCALAR), name));
  if (H5Aexists(loc, name) > 0) check(H5Adelete(loc, name), name);
  h5::Handle a(
      checkId(H5Acreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), name));
  check(H5Awrite(a.get(), type.get(), value.empty() ? "" : value.c_str()), name);
}

/// Creates column c of /history, extendible, with `rows` rows.
hid_t createColumn(hid_t group, int c, hsize_t rows) {
  hsize_t unlimited = H5S_UNLIMITED, chunk = 1024;
  h5::Handle space(checkId(H5Screate_simple(1, &rows, &unlimited), kColumns[c].name));
  h5::Handle dcpl(checkId(H5Pcreate(H5P_DATASET_CREATE), kColumns[c].name));
  check(H5Pset_chunk(dcpl.get(), 1, &chunk), kColumns[c].name);
  const hid_t d = checkId(
      H5Dcreate2(group, kColumns[c].name, kColumns[c].integer ? H5T_STD_I64LE : H5T_IEEE_F64LE,
                 space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      kColumns[c].name);
  stringAttr(d, "units", kColumns[c].units);
  return d;
}

template <class T>
void scalarAttr(hid_t loc, const char* name, T value, hid_t type) {
  h5::Handle space(checkId(H5Screate(H5S_SCALAR), name));
  if (H5Aexists(loc, name) > 0) check(H5Adelete(loc, name), name);
  h5::Handle a(checkId(H5Acreate2(loc, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), name));
  check(H5Awrite(a.get(), type, &value), name);
}

std::string folderOf(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

}  // namespace

std::string storedHistoryConfig(const std::string& path) {
  h5::silenceErrors();
  h5::Handle f = h5::openSerial(path);
  std::string config;
  if (!f.valid() || !h5::readStringAttr(f.get(), "config", config)) return std::string();
  return config;
}

struct HistoryWriter::Impl {
  SpaceReserve reserve;  ///< room for the close, released just before it
  hid_t file = -1;
  hid_t group = -1;
  hid_t dsets[kNumColumns];

  Impl() {
    for (hid_t& d : dsets) d = -1;
  }
  void close() {
    for (hid_t& d : dsets) {
      if (d >= 0) H5Dclose(d);
      d = -1;
    }
    if (group >= 0) H5Gclose(group);
    reserve.release();
    if (file >= 0) H5Fclose(file);
    group = file = -1;
  }
};

HistoryWriter::HistoryWriter(const std::string& path, const HistoryAttributes& at,
                             double resume_time)
    : m_impl(std::make_unique<Impl>()),
      m_path(path),
      m_last_flush(std::chrono::steady_clock::now()) {
  h5::silenceErrors();
  Impl& m = *m_impl;
  const bool resume = resume_time >= 0.0;
  try {
    if (resume) {
      m.file = checkId(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open");
      m.group = checkId(H5Gopen2(m.file, "/history", H5P_DEFAULT), "open /history");
      // A history begun by an older icedem lacks the later columns (the
      // feed's): they are added below, filled for its rows.
      std::vector<int> missing;
      for (int c = 0; c < kNumColumns; ++c) {
        if (H5Lexists(m.group, kColumns[c].name, H5P_DEFAULT) <= 0 && c > 0) {
          missing.push_back(c);
          continue;
        }
        m.dsets[c] = checkId(H5Dopen2(m.group, kColumns[c].name, H5P_DEFAULT), kColumns[c].name);
      }
      // Keep the rows with time <= resume_time. Both are step * dt, so half a
      // step of tolerance is plenty; a fraction of the sample interval is not:
      // a restart a few steps before a sample would keep that sample and then
      // record it again.
      h5::Handle space(checkId(H5Dget_space(m.dsets[0]), "time"));
      hsize_t n = 0;
      H5Sget_simple_extent_dims(space.get(), &n, nullptr);
      std::vector<double> t(n);
      if (n > 0)
        check(H5Dread(m.dsets[0], H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()),
              "read time");
      hsize_t keep = 0;
      const double tol = 0.5 * at.time_step;
      while (keep < n && t[keep] <= resume_time + tol) ++keep;
      for (int c = 0; c < kNumColumns; ++c)
        if (std::find(missing.begin(), missing.end(), c) == missing.end())
          check(H5Dset_extent(m.dsets[c], &keep), "truncate");
      for (int c : missing) {
        // Without feed: the lattice's count, nothing fed or removed.
        m.dsets[c] = createColumn(m.group, c, keep);
        if (keep == 0) continue;
        const bool count = std::string(kColumns[c].name) == "particles";
        if (kColumns[c].integer) {
          const std::vector<int64_t> v(keep, count ? at.particles : 0);
          check(H5Dwrite(m.dsets[c], H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
                kColumns[c].name);
        } else {
          // An older history has no element speeds: its rows say "not recorded".
          const bool speed = std::string(kColumns[c].name) == "max_element_speed";
          const std::vector<double> v(keep, speed ? std::nan("") : 0.0);
          check(H5Dwrite(m.dsets[c], H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
                kColumns[c].name);
        }
      }
      m_rows = static_cast<int64_t>(keep);
      if (keep > 0) m_last_time = t[keep - 1];
    } else {
      m.file = checkId(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create");
      m.group = checkId(H5Gcreate2(m.file, "/history", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                        "create /history");
      for (int c = 0; c < kNumColumns; ++c) m.dsets[c] = createColumn(m.group, c, 0);
    }
    const hid_t root = m.file;
    stringAttr(root, "icedem_version", at.version);
    stringAttr(root, "config", at.config);
    stringAttr(root, "case_name", at.case_name);
    stringAttr(root, "failure_model", at.failure_model);
    scalarAttr(root, "rank_count", at.rank_count, H5T_NATIVE_INT64);
    scalarAttr(root, "pile_fixed", at.pile_fixed, H5T_NATIVE_INT64);
    scalarAttr(root, "particles", at.particles, H5T_NATIVE_INT64);
    scalarAttr(root, "bonds", at.bonds, H5T_NATIVE_INT64);
    scalarAttr(root, "time_step", at.time_step, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "sample_interval", at.sample_interval, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "ice_speed", at.ice_speed, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "ice_thickness", at.ice_thickness, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "ice_lattice_thickness", at.ice_lattice_thickness, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "ice_mass_thickness", at.ice_mass_thickness, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "ice_compressive_strength", at.ice_compressive_strength, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "pile_diameter", at.pile_diameter, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "pile_mass", at.pile_mass, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "pile_stiffness", at.pile_stiffness, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "pile_damping_ratio", at.pile_damping_ratio, H5T_NATIVE_DOUBLE);
    scalarAttr(root, "pile_natural_frequency_hz", at.pile_natural_frequency_hz, H5T_NATIVE_DOUBLE);
    check(H5Fflush(m.file, H5F_SCOPE_GLOBAL), "flush");
    m.reserve = SpaceReserve(path + ".reserve");
  } catch (const std::exception& e) {
    m.close();
    // A file this writer created and could not complete is no history: it
    // must not block the next run in the folder.
    if (!resume) std::remove(path.c_str());
    throw std::runtime_error(std::string(resume ? "cannot continue the history file "
                                                : "cannot create the history file ") +
                             path + ": " + e.what());
  }
}

HistoryWriter::~HistoryWriter() {
  flush();
  m_impl->close();
}

void HistoryWriter::fail(const std::string& why) {
  m_error = why;
  m_buffer.clear();
}

void HistoryWriter::append(const HistorySample& s) {
  if (!m_error.empty()) return;
  m_buffer.push_back(s);
  const double since =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - m_last_flush).count();
  if (m_buffer.size() >= 256 || since >= kFlushSeconds) flush();
}

void HistoryWriter::flush() {
  m_last_flush = std::chrono::steady_clock::now();
  if (m_buffer.empty() || !m_error.empty()) return;
  Impl& m = *m_impl;
  const hsize_t add = m_buffer.size();
  const hsize_t start = static_cast<hsize_t>(m_rows), total = start + add;
  // Room first: the rows, a new chunk per column, and the reserve.
  const double need =
      static_cast<double>(add) * kNumColumns * 8.0 + kNumColumns * 8.0 * 1024.0 + kReserveBytes;
  const double free = freeBytes(folderOf(m_path));
  if (free >= 0.0 && free < need) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%.3g MB free, a write needs %.3g MB (its rows and 1 MB to spare)", free / 1e6,
                  need / 1e6);
    fail("no room for the history in " + m_path + ": " + buf);
    return;
  }
  try {
    std::vector<double> dv(add);
    std::vector<int64_t> iv(add);
    for (int c = 0; c < kNumColumns; ++c) {
      check(H5Dset_extent(m.dsets[c], &total), "extend");
      h5::Handle fspace(checkId(H5Dget_space(m.dsets[c]), "space"));
      check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &start, nullptr, &add, nullptr),
            "select");
      h5::Handle mspace(checkId(H5Screate_simple(1, &add, nullptr), "space"));
      if (kColumns[c].integer) {
        for (hsize_t k = 0; k < add; ++k) iv[k] = intColumn(m_buffer[k], c);
        check(H5Dwrite(m.dsets[c], H5T_NATIVE_INT64, mspace.get(), fspace.get(), H5P_DEFAULT,
                       iv.data()),
              "write");
      } else {
        for (hsize_t k = 0; k < add; ++k) dv[k] = realColumn(m_buffer[k], c);
        check(H5Dwrite(m.dsets[c], H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT,
                       dv.data()),
              "write");
      }
    }
    check(H5Fflush(m.file, H5F_SCOPE_GLOBAL), "flush");
  } catch (const std::exception& e) {
    fail("cannot write the history " + m_path + ": " + e.what());
    // Closed now, with the reserve's room: what HDF5 holds dirty goes to
    // disk if it can, and the library is left in a clean state.
    m.close();
    return;
  }
  m_rows = static_cast<int64_t>(total);
  m_last_time = m_buffer.back().time;
  m_buffer.clear();
}

}  // namespace icedem
