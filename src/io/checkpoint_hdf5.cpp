#include "checkpoint_hdf5.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace icedem {
namespace h5 {

namespace {

void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error(what + ": " + errorText());
}

hid_t checkId(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error(what + ": " + errorText());
  return id;
}

herr_t innermost(unsigned n, const H5E_error2_t* e, void* data) {
  // Walked upward: the first entry is the innermost, where the cause is.
  if (n == 0 && e && e->desc) *static_cast<std::string*>(data) = e->desc;
  return 0;
}

Handle mpioFapl() {
  Handle fapl(checkId(H5Pcreate(H5P_FILE_ACCESS), "file access list"));
  check(H5Pset_fapl_mpio(fapl.get(), MPI_COMM_WORLD, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  // Metadata written collectively (one writer, no contention).
  check(H5Pset_coll_metadata_write(fapl.get(), true), "collective metadata");
  return fapl;
}

Handle collectiveTransfer() {
  Handle dxpl(checkId(H5Pcreate(H5P_DATASET_XFER), "transfer list"));
  check(H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
  return dxpl;
}

template <class T>
void scalarAttr(hid_t loc, const char* name, const T& value, hid_t file_type, hid_t mem_type) {
  Handle space(checkId(H5Screate(H5S_SCALAR), "space"));
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  Handle a(checkId(H5Acreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), name));
  check(H5Awrite(a.get(), mem_type, &value), name);
}

template <class T>
bool readScalarAttr(hid_t loc, const char* name, T& out, H5T_class_t cls, hid_t mem_type) {
  if (H5Aexists(loc, name) <= 0) return false;
  Handle a(H5Aopen(loc, name, H5P_DEFAULT));
  if (!a.valid()) return false;
  Handle type(H5Aget_type(a.get()));
  Handle space(H5Aget_space(a.get()));
  if (!type.valid() || !space.valid() || H5Tget_class(type.get()) != cls ||
      H5Sget_simple_extent_npoints(space.get()) != 1)
    return false;
  return H5Aread(a.get(), mem_type, &out) >= 0;
}

}  // namespace

void silenceErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string errorText() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &desc);
  // The file drivers quote the system's message: "..., error message = 'No
  // space left on device', ...". That is the cause; the rest is offsets.
  const std::string key = "error message = '";
  const size_t at = desc.find(key);
  if (at != std::string::npos) {
    const size_t end = desc.find('\'', at + key.size());
    desc = desc.substr(at + key.size(),
                       end == std::string::npos ? std::string::npos : end - at - key.size());
  }
  for (char& c : desc)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (desc.size() > 200) desc = desc.substr(0, 200) + "...";
  return desc.empty() ? std::string("unknown HDF5 error") : desc;
}

std::string AgreedSteps::firstError() const {
  const double who = m_comm.minAll(m_mine.empty() ? static_cast<double>(m_comm.size())
                                                  : static_cast<double>(m_comm.rank()));
  if (who >= m_comm.size()) return std::string();
  std::string msg = m_mine;
  m_comm.broadcast(msg, static_cast<int>(who));
  return msg;
}

bool Handle::close() {
  if (m_id < 0) return true;
  herr_t e = 0;
  switch (H5Iget_type(m_id)) {
    case H5I_FILE:
      e = H5Fclose(m_id);
      break;
    default:
      reset();
      return true;
  }
  m_id = -1;
  return e >= 0;
}

void Handle::reset() {
  if (m_id < 0) return;
  switch (H5Iget_type(m_id)) {
    case H5I_FILE:
      H5Fclose(m_id);
      break;
    case H5I_GROUP:
      H5Gclose(m_id);
      break;
    case H5I_DATASET:
      H5Dclose(m_id);
      break;
    case H5I_DATASPACE:
      H5Sclose(m_id);
      break;
    case H5I_DATATYPE:
      H5Tclose(m_id);
      break;
    case H5I_ATTR:
      H5Aclose(m_id);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(m_id);
      break;
    default:
      break;
  }
  m_id = -1;
}

Handle createParallel(const std::string& path) {
  silenceErrors();
  Handle fapl = mpioFapl();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()));
  if (!f.valid()) throw std::runtime_error("cannot create " + path + ": " + errorText());
  return f;
}

Handle openParallel(const std::string& path) {
  silenceErrors();
  Handle fapl = mpioFapl();
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()));
}

Handle openSerial(const std::string& path) {
  silenceErrors();
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
}

std::vector<int64_t> liveRows(const std::vector<int64_t>& gids, bool dense,
                              const Communicator& comm) {
  if (dense) return gids;
  std::vector<double> mine(gids.size());
  for (size_t k = 0; k < gids.size(); ++k) std::memcpy(&mine[k], &gids[k], sizeof(double));
  std::vector<double> all = comm.gatherv(mine, 0);
  comm.broadcast(all, 0);
  std::vector<int64_t> live(all.size());
  for (size_t k = 0; k < all.size(); ++k) std::memcpy(&live[k], &all[k], sizeof(double));
  std::sort(live.begin(), live.end());
  std::vector<int64_t> rows(gids.size());
  for (size_t k = 0; k < gids.size(); ++k)
    rows[k] = std::lower_bound(live.begin(), live.end(), gids[k]) - live.begin();
  return rows;
}

void ownedInGidOrder(const ParticleStore& h, std::vector<int32_t>& order,
                     std::vector<int64_t>& gids) {
  const int n = h.nOwned();
  order.resize(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    return h.gid[static_cast<size_t>(a)] < h.gid[static_cast<size_t>(b)];
  });
  gids.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
    gids[static_cast<size_t>(k)] = h.gid[static_cast<size_t>(order[static_cast<size_t>(k)])];
}

std::vector<RowRun> rowRuns(const std::vector<int64_t>& g) {
  std::vector<RowRun> runs;
  for (size_t k = 0; k < g.size();) {
    size_t e = k + 1;
    while (e < g.size() && g[e] == g[e - 1] + 1) ++e;
    runs.push_back({static_cast<hsize_t>(g[k]), static_cast<hsize_t>(e - k)});
    k = e;
  }
  return runs;
}

void writeRows(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, hsize_t rows,
               hsize_t width, const std::vector<RowRun>& runs, const void* data) {
  const int rank = width > 0 ? 2 : 1;
  const hsize_t dims[2] = {rows, width};
  Handle fspace(checkId(H5Screate_simple(rank, dims, nullptr), name));
  Handle dcpl(checkId(H5Pcreate(H5P_DATASET_CREATE), name));
  // Every row is written: no fill pass.
  check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), name);
  Handle d(
      checkId(H5Dcreate2(loc, name, file_type, fspace.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
              std::string("create ") + name));
  hsize_t local = 0;
  if (runs.empty()) {
    check(H5Sselect_none(fspace.get()), name);
  } else {
    bool first = true;
    for (const RowRun& r : runs) {
      const hsize_t start[2] = {r.start, 0}, count[2] = {r.count, width};
      check(H5Sselect_hyperslab(fspace.get(), first ? H5S_SELECT_SET : H5S_SELECT_OR, start,
                                nullptr, count, nullptr),
            name);
      first = false;
      local += r.count;
    }
  }
  const hsize_t mdim = local * (width > 0 ? width : 1);
  const hsize_t one = 1;
  Handle mspace(checkId(H5Screate_simple(1, mdim > 0 ? &mdim : &one, nullptr), name));
  if (mdim == 0) check(H5Sselect_none(mspace.get()), name);
  Handle dxpl = collectiveTransfer();
  check(H5Dwrite(d.get(), mem_type, mspace.get(), fspace.get(), dxpl.get(), data),
        std::string("write ") + name);
}

void writeSmall(hid_t loc, const char* name, const std::vector<double>& values, bool root) {
  const hsize_t n = values.size();
  std::vector<RowRun> runs;
  if (root && n > 0) runs.push_back({0, n});
  writeRows(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, 0, runs, values.data());
}

bool readRows(hid_t loc, const char* name, hid_t mem_type, hsize_t first, hsize_t count,
              hsize_t width, void* out) {
  // Every rank takes part in each collective read, also after a failure.
  Handle d(H5Dopen2(loc, name, H5P_DEFAULT));
  if (!d.valid()) return false;
  Handle fspace(H5Dget_space(d.get()));
  if (!fspace.valid()) return false;
  const hsize_t start[2] = {first, 0}, cnt[2] = {count, width};
  herr_t e = count > 0
                 ? H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, cnt, nullptr)
                 : H5Sselect_none(fspace.get());
  if (e < 0) return false;
  const hsize_t mdim = count * (width > 0 ? width : 1), one = 1;
  Handle mspace(H5Screate_simple(1, mdim > 0 ? &mdim : &one, nullptr));
  if (mdim == 0) H5Sselect_none(mspace.get());
  Handle dxpl = collectiveTransfer();
  return H5Dread(d.get(), mem_type, mspace.get(), fspace.get(), dxpl.get(), out) >= 0;
}

void stringAttr(hid_t loc, const char* name, const std::string& value) {
  Handle type(checkId(H5Tcopy(H5T_C_S1), name));
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), name);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), name);
  Handle space(checkId(H5Screate(H5S_SCALAR), name));
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  Handle a(checkId(H5Acreate2(loc, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), name));
  check(H5Awrite(a.get(), type.get(), value.empty() ? "" : value.c_str()), name);
}

void int64Attr(hid_t loc, const char* name, int64_t value) {
  scalarAttr(loc, name, value, H5T_STD_I64LE, H5T_NATIVE_INT64);
}
void uint64Attr(hid_t loc, const char* name, uint64_t value) {
  scalarAttr(loc, name, value, H5T_STD_U64LE, H5T_NATIVE_UINT64);
}
void doubleAttr(hid_t loc, const char* name, double value) {
  scalarAttr(loc, name, value, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

bool readStringAttr(hid_t loc, const char* name, std::string& out) {
  if (H5Aexists(loc, name) <= 0) return false;
  Handle a(H5Aopen(loc, name, H5P_DEFAULT));
  if (!a.valid()) return false;
  Handle type(H5Aget_type(a.get()));
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING ||
      H5Tis_variable_str(type.get()) != 0)
    return false;
  const size_t n = H5Tget_size(type.get());
  Handle mtype(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.get(), n);
  H5Tset_strpad(mtype.get(), H5T_STR_NULLTERM);
  std::vector<char> buf(n + 1, '\0');
  if (H5Aread(a.get(), mtype.get(), buf.data()) < 0) return false;
  out.assign(buf.data());
  return true;
}

bool readInt64Attr(hid_t loc, const char* name, int64_t& out) {
  return readScalarAttr(loc, name, out, H5T_INTEGER, H5T_NATIVE_INT64);
}
bool readUint64Attr(hid_t loc, const char* name, uint64_t& out) {
  return readScalarAttr(loc, name, out, H5T_INTEGER, H5T_NATIVE_UINT64);
}
bool readDoubleAttr(hid_t loc, const char* name, double& out) {
  return readScalarAttr(loc, name, out, H5T_FLOAT, H5T_NATIVE_DOUBLE);
}

std::vector<hsize_t> datasetDims(hid_t loc, const char* path) {
  if (H5Lexists(loc, path, H5P_DEFAULT) <= 0) return {};
  Handle d(H5Dopen2(loc, path, H5P_DEFAULT));
  if (!d.valid()) return {};
  Handle space(H5Dget_space(d.get()));
  if (!space.valid()) return {};
  const int nd = H5Sget_simple_extent_ndims(space.get());
  if (nd <= 0) return {};
  std::vector<hsize_t> dims(static_cast<size_t>(nd));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

bool readSmall(hid_t loc, const char* name, std::vector<double>& out) {
  const std::vector<hsize_t> dims = datasetDims(loc, name);
  if (dims.size() != 1) return false;
  out.assign(dims[0], 0.0);
  Handle d(H5Dopen2(loc, name, H5P_DEFAULT));
  if (!d.valid()) return false;
  if (dims[0] == 0) return true;
  return H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0;
}

void testDelay() {
  static const long ms = [] {
    const char* s = std::getenv("ICEDEM_TEST_CHECKPOINT_DELAY_MS");
    return s ? std::atol(s) : 0L;
  }();
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

}  // namespace h5
}  // namespace icedem
