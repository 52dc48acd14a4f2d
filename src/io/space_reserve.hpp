#pragma once
// Private to src/io: disk space held back for closing an HDF5 file. A file
// whose close fails (its metadata cannot be written: the disk filled during
// the write) leaves HDF5 with a half-closed file that crashes the library's
// clean-up at exit (HDF5 1.10, H5F__close_cb at MPI_Finalize). A writer
// therefore allocates a small reserve file before it writes and, when a
// write fails, deletes it first: the close then finds room for its metadata.
#include <string>

namespace icedem {

class SpaceReserve {
 public:
  /// Metadata a close writes, with room to spare [bytes].
  static constexpr double kBytes = 1 << 20;

  SpaceReserve() = default;
  /// Allocates kBytes in file `path` (posix_fallocate); holds nothing when
  /// that fails (no room left already: the writer's own check refuses then).
  explicit SpaceReserve(std::string path);
  ~SpaceReserve() { release(); }
  SpaceReserve(const SpaceReserve&) = delete;
  SpaceReserve& operator=(const SpaceReserve&) = delete;
  SpaceReserve(SpaceReserve&& o) noexcept : m_path(std::move(o.m_path)) { o.m_path.clear(); }
  SpaceReserve& operator=(SpaceReserve&& o) noexcept {
    if (this != &o) {
      release();
      m_path = std::move(o.m_path);
      o.m_path.clear();
    }
    return *this;
  }

  /// Deletes the reserve file now, giving its space back.
  void release();

 private:
  std::string m_path;
};

}  // namespace icedem
