#include "icedem/io/history_writer.hpp"

#include <hdf5.h>

#include <stdexcept>

#include "checkpoint_hdf5.hpp"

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
};
constexpr int kNumColumns = sizeof(kColumns) / sizeof(kColumns[0]);

double realColumn(const HistorySample& s, int c) {
  const double v[] = {s.time,    s.force_x,    s.force_y,       s.moment_z,
                      s.pile_x,  s.pile_y,     s.pile_rotation, s.pile_vx,
                      s.pile_vy, s.pile_omega, s.ice_speed,     s.relative_velocity};
  return v[c];
}
int64_t intColumn(const HistorySample& s, int c) {
  const int64_t v[] = {s.bond_failures, s.bond_failures_total, s.pile_contacts,
                       s.bond_failures_shear_total, s.bond_failures_instant_total};
  return v[c - 12];
}

void check(herr_t e, const char* what) {
  if (e < 0) throw std::runtime_error(std::string("HDF5 error in history file: ") + what);
}

void stringAttr(hid_t loc, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, type, value.empty() ? "" : value.c_str()), name);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

template <class T>
void scalarAttr(hid_t loc, const char* name, T value, hid_t type) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, type, &value), name);
  H5Aclose(a);
  H5Sclose(space);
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
  hid_t file = -1;
  hid_t group = -1;
  hid_t dsets[kNumColumns];
};

HistoryWriter::HistoryWriter(const std::string& path, const HistoryAttributes& at,
                             double resume_time)
    : m_impl(std::make_unique<Impl>()) {
  Impl& m = *m_impl;
  if (resume_time >= 0.0) {
    m.file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (m.file < 0)
      throw std::runtime_error("cannot open the history file " + path + " to continue it");
    m.group = H5Gopen2(m.file, "/history", H5P_DEFAULT);
    for (int c = 0; c < kNumColumns; ++c)
      m.dsets[c] = H5Dopen2(m.group, kColumns[c].name, H5P_DEFAULT);
    // Keep the rows with time <= resume_time. Both are step * dt, so half a
    // step of tolerance is plenty; a fraction of the sample interval is not:
    // a restart a few steps before a sample would keep that sample and then
    // record it again.
    hid_t space = H5Dget_space(m.dsets[0]);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    H5Sclose(space);
    std::vector<double> t(n);
    if (n > 0)
      check(H5Dread(m.dsets[0], H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()),
            "read time");
    hsize_t keep = 0;
    const double tol = 0.5 * at.time_step;
    while (keep < n && t[keep] <= resume_time + tol) ++keep;
    for (int c = 0; c < kNumColumns; ++c) check(H5Dset_extent(m.dsets[c], &keep), "truncate");
    m_rows = static_cast<int64_t>(keep);
  } else {
    m.file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (m.file < 0) throw std::runtime_error("cannot create the history file " + path);
    m.group = H5Gcreate2(m.file, "/history", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
    for (int c = 0; c < kNumColumns; ++c) {
      hid_t space = H5Screate_simple(1, &zero, &unlimited);
      hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(dcpl, 1, &chunk);
      m.dsets[c] = H5Dcreate2(m.group, kColumns[c].name,
                              kColumns[c].integer ? H5T_STD_I64LE : H5T_IEEE_F64LE, space,
                              H5P_DEFAULT, dcpl, H5P_DEFAULT);
      stringAttr(m.dsets[c], "units", kColumns[c].units);
      H5Pclose(dcpl);
      H5Sclose(space);
    }
  }
  hid_t root = m.file;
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
  H5Fflush(m.file, H5F_SCOPE_GLOBAL);
}

HistoryWriter::~HistoryWriter() {
  try {
    flush();
  } catch (...) {
  }
  Impl& m = *m_impl;
  for (int c = 0; c < kNumColumns; ++c) H5Dclose(m.dsets[c]);
  if (m.group >= 0) H5Gclose(m.group);
  if (m.file >= 0) H5Fclose(m.file);
}

void HistoryWriter::append(const HistorySample& s) {
  m_buffer.push_back(s);
  if (m_buffer.size() >= 256) flush();
}

void HistoryWriter::flush() {
  if (m_buffer.empty()) return;
  Impl& m = *m_impl;
  const hsize_t add = m_buffer.size();
  const hsize_t start = static_cast<hsize_t>(m_rows), total = start + add;
  std::vector<double> dv(add);
  std::vector<int64_t> iv(add);
  for (int c = 0; c < kNumColumns; ++c) {
    check(H5Dset_extent(m.dsets[c], &total), "extend");
    hid_t fspace = H5Dget_space(m.dsets[c]);
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &start, nullptr, &add, nullptr);
    hid_t mspace = H5Screate_simple(1, &add, nullptr);
    if (kColumns[c].integer) {
      for (hsize_t k = 0; k < add; ++k) iv[k] = intColumn(m_buffer[k], c);
      check(H5Dwrite(m.dsets[c], H5T_NATIVE_INT64, mspace, fspace, H5P_DEFAULT, iv.data()),
            "write");
    } else {
      for (hsize_t k = 0; k < add; ++k) dv[k] = realColumn(m_buffer[k], c);
      check(H5Dwrite(m.dsets[c], H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, dv.data()),
            "write");
    }
    H5Sclose(mspace);
    H5Sclose(fspace);
  }
  m_rows = static_cast<int64_t>(total);
  m_buffer.clear();
  H5Fflush(m.file, H5F_SCOPE_GLOBAL);
}

}  // namespace icedem
