/// \file lab_file.cpp
/// Serial HDF5 writer of lab_file.hpp (one process writes, no MPI-IO).
#include "icedem/io/lab_file.hpp"

#include <hdf5.h>

#include <string>

#include "checkpoint_hdf5.hpp"
#include "icedem/io/output_error.hpp"

namespace icedem {
namespace {

void checked(hid_t id, const std::string& what) {
  if (id < 0) throw OutputError(what + ": " + h5::errorText());
}

void stringAttribute(hid_t loc, const char* name, const std::string& value) {
  h5::Handle type(H5Tcopy(H5T_C_S1));
  checked(type.get(), std::string("lab file: attribute ") + name);
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  h5::Handle space(H5Screate(H5S_SCALAR));
  h5::Handle attr(H5Acreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  checked(attr.get(), std::string("lab file: attribute ") + name);
  const char* text = value.empty() ? "" : value.c_str();
  if (H5Awrite(attr.get(), type.get(), text) < 0)
    throw OutputError(std::string("lab file: attribute ") + name + ": " + h5::errorText());
}

void doubleAttribute(hid_t loc, const char* name, double value) {
  h5::Handle space(H5Screate(H5S_SCALAR));
  h5::Handle attr(H5Acreate2(loc, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  checked(attr.get(), std::string("lab file: attribute ") + name);
  if (H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    throw OutputError(std::string("lab file: attribute ") + name + ": " + h5::errorText());
}

/// The unit a column's name ends with (stress_Pa, velocity_far_m_s); "1" for
/// none (strains, counts).
std::string unitOf(const std::string& name) {
  const char* units[][2] = {{"_m_s", "m/s"}, {"_Pa", "Pa"}, {"_N", "N"}, {"_m", "m"}, {"_s", "s"}};
  for (const auto& u : units) {
    const std::string suffix = u[0];
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return u[1];
  }
  return "1";
}

void column(hid_t loc, const std::string& name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  h5::Handle space(H5Screate_simple(1, &n, nullptr));
  h5::Handle set(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT));
  checked(set.get(), "lab file: dataset " + name);
  if (n > 0 && H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw OutputError("lab file: dataset " + name + ": " + h5::errorText());
  stringAttribute(set.get(), "units", unitOf(name));
}

}  // namespace

void writeLabFile(const std::string& path, const std::string& specimen,
                  const std::vector<std::pair<std::string, double>>& results,
                  const std::vector<LabCurve>& curves, const std::string& config_toml) {
  h5::Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  checked(file.get(), "cannot create " + path);
  stringAttribute(file.get(), "specimen", specimen);
  stringAttribute(file.get(), "config", config_toml);
  {
    h5::Handle res(H5Gcreate2(file.get(), "results", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    checked(res.get(), "lab file: group results");
    for (const auto& kv : results) doubleAttribute(res.get(), kv.first.c_str(), kv.second);
  }
  h5::Handle all(H5Gcreate2(file.get(), "curves", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  checked(all.get(), "lab file: group curves");
  for (const LabCurve& c : curves) {
    h5::Handle g(H5Gcreate2(all.get(), c.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    checked(g.get(), "lab file: group curves/" + c.name);
    std::string order;
    for (size_t k = 0; k < c.columns.size(); ++k) {
      std::vector<double> v;
      v.reserve(c.rows.size());
      for (const auto& r : c.rows) v.push_back(k < r.size() ? r[k] : 0.0);
      column(g.get(), c.columns[k], v);
      order += (k ? "," : "") + c.columns[k];
    }
    stringAttribute(g.get(), "columns", order);
  }
  all.reset();
  if (!file.close()) throw OutputError("cannot close " + path + ": " + h5::errorText());
}

}  // namespace icedem
