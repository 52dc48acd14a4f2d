#pragma once
/// \file output_error.hpp
/// A run's outputs that cannot be written (a full disk, a quota, a file that
/// cannot be created), and the free space the writers check before writing.
#include <stdexcept>
#include <string>

namespace icedem {

/// Writing an output failed. Every rank throws it together, after the ranks
/// agreed on it: rank 0 prints its one line and the run ends with exit code
/// 1, with no MPI_Abort (nothing crashes, every file is closed).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bytes free for an ordinary writer in the file system holding `path` (or
/// its nearest existing parent folder); negative when it cannot be told.
double freeBytes(const std::string& path);

/// Turns HDF5's automatic printing of its error stack off: a failed HDF5
/// call is reported as one line by the caller (h5::errorText).
void silenceHdf5Errors();

}  // namespace icedem
