#pragma once
// Private to src/io: the parallel HDF5 plumbing shared by checkpoints and
// snapshots. Files are opened with MPI-IO on MPI_COMM_WORLD; every
// per-particle dataset has one row per global id (gids are dense 0..N-1), and
// each rank writes its owned rows as a union of hyperslabs, one per run of
// contiguous gids, in one collective transfer.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/particle_store.hpp"

namespace icedem {
namespace h5 {

/// Turns off HDF5's printing of its error stack (we report one line ourselves).
void silenceErrors();

/// The innermost message of HDF5's current error stack, on one line (the
/// system's error text where HDF5 quotes one: "No space left on device");
/// "unknown HDF5 error" when the stack is empty. Call it right after the
/// failed call (the next HDF5 call clears the stack).
std::string errorText();

/// Closes an HDF5 handle (file, group, dataset, space, type, plist, attribute).
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : m_id(id) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : m_id(o.m_id) { o.m_id = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      m_id = o.m_id;
      o.m_id = -1;
    }
    return *this;
  }
  hid_t get() const { return m_id; }
  bool valid() const { return m_id >= 0; }
  void reset();
  /// Closes now and returns false if closing failed (a file's close
  /// writes its metadata: a full disk shows there).
  bool close();

 private:
  hid_t m_id = -1;
};

/// Collective over MPI_COMM_WORLD: creates (truncating) a file for MPI-IO.
Handle createParallel(const std::string& path);
/// Collective over MPI_COMM_WORLD: opens a file read-only for MPI-IO (invalid on failure).
Handle openParallel(const std::string& path);
/// One process: opens a file read-only with the default (POSIX) driver.
Handle openSerial(const std::string& path);

/// A run of contiguous rows [start, start + count).
struct RowRun {
  hsize_t start, count;
};
/// Runs of contiguous values of an ascending list of gids.
std::vector<RowRun> rowRuns(const std::vector<int64_t>& sorted_gids);

/// The owned particles of `h` in gid order: `order` holds their local
/// indices, `gids` their gids (checkpoints and snapshots write rows by gid).
void ownedInGidOrder(const ParticleStore& h, std::vector<int32_t>& order,
                     std::vector<int64_t>& gids);

/// Collective: the rows of the owned gids (ascending) among every rank's.
/// `dense` (no feed: gids are 0..N-1): the gid itself; else its rank among
/// the live gids (a fed run's gids have gaps where elements were removed).
std::vector<int64_t> liveRows(const std::vector<int64_t>& gids, bool dense,
                              const Communicator& comm);

/// Collective: creates the dataset `name` under `loc`, `rows` rows of
/// `width` values (width 0: a 1-D dataset), and writes this rank's rows
/// `runs` from `data` (rows in run order, `width` values each).
void writeRows(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, hsize_t rows,
               hsize_t width, const std::vector<RowRun>& runs, const void* data);

/// Collective: a small 1-D double dataset whose values rank 0 writes.
void writeSmall(hid_t loc, const char* name, const std::vector<double>& values, bool root);

/// Collective (every rank must call it, with its own block): reads rows
/// [first, first + count) of a dataset of `width` values per row (0: 1-D).
/// Returns false if the dataset cannot be read.
bool readRows(hid_t loc, const char* name, hid_t mem_type, hsize_t first, hsize_t count,
              hsize_t width, void* out);

/// Collective when the file is parallel: every rank writes the same value.
void stringAttr(hid_t loc, const char* name, const std::string& value);
void int64Attr(hid_t loc, const char* name, int64_t value);
void uint64Attr(hid_t loc, const char* name, uint64_t value);
void doubleAttr(hid_t loc, const char* name, double value);

/// Attribute readers; false if absent or of another kind.
bool readStringAttr(hid_t loc, const char* name, std::string& out);
bool readInt64Attr(hid_t loc, const char* name, int64_t& out);
bool readUint64Attr(hid_t loc, const char* name, uint64_t& out);
bool readDoubleAttr(hid_t loc, const char* name, double& out);

/// Dimensions of dataset `path` (relative to `loc`); empty if it does not exist.
std::vector<hsize_t> datasetDims(hid_t loc, const char* path);
/// Reads a whole small 1-D double dataset; false on failure.
bool readSmall(hid_t loc, const char* name, std::vector<double>& out);

/// A collective write in steps that may fail on some ranks only (a full
/// disk shows on the ranks that write): each rank keeps its first failure
/// and still makes every collective call its peers make; after each step
/// the ranks agree, and once one failed all skip the remaining steps.
class AgreedSteps {
 public:
  explicit AgreedSteps(const Communicator& comm) : m_comm(comm) {}
  /// Runs `f` (unless a step failed already), then agrees (collective).
  template <class F>
  void step(F&& f) {
    if (m_failed) return;
    try {
      f();
    } catch (const std::exception& e) {
      m_mine = e.what();
    }
    agree();
  }
  /// Records a failure found outside a step, and agrees (collective).
  void check(bool ok, const std::string& why) {
    if (!ok && m_mine.empty()) m_mine = why;
    agree();
  }
  bool failed() const { return m_failed; }
  /// Collective: the failure of the lowest rank that had one, on every rank.
  std::string firstError() const;

 private:
  void agree() { m_failed = m_comm.anyAll(!m_mine.empty()); }
  Communicator m_comm;
  std::string m_mine;
  bool m_failed = false;
};

/// Sleeps ICEDEM_TEST_CHECKPOINT_DELAY_MS milliseconds if that variable is
/// set (tests kill a run in the middle of a write).
void testDelay();

}  // namespace h5
}  // namespace icedem
