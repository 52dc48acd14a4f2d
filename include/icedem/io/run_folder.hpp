#pragma once
/// \file run_folder.hpp
/// What a run leaves in its output folder OUT (docs/output-format.md):
/// OUT/history.h5, OUT/checkpoints/ckpt_<step>.h5, OUT/snapshots/snap_<i>.h5
/// and OUT/snapshots.xdmf. A fresh run into a folder that holds another
/// run's results would truncate that history and delete its checkpoints and
/// snapshots, so `icedem run` refuses such a folder unless told
/// `--overwrite`; then only these files go, nothing else in the folder.
#include <cstdint>
#include <string>

namespace icedem {

struct RunFolderContents {
  bool history = false;
  int64_t checkpoints = 0;  ///< ckpt_<step>.h5, complete or not (.tmp)
  int64_t snapshots = 0;    ///< snap_<index>.h5 (.tmp included)
  bool xdmf = false;

  bool empty() const { return !history && checkpoints == 0 && snapshots == 0 && !xdmf; }
  /// "history.h5, 3 checkpoints, 51 snapshots": what is there, for messages.
  std::string describe() const;
};

/// The run results in `dir` (nothing when the folder does not exist).
RunFolderContents inspectRunFolder(const std::string& dir);

/// Why `--overwrite` must not clear `dir`: a results folder of it
/// (checkpoints/, snapshots/) is a symbolic link leading out of `dir`, so
/// clearing would delete files elsewhere. Empty when clearing is safe.
std::string unsafeToClear(const std::string& dir);

/// Removes the run results of `dir` (the files listed above and the exit
/// status file, none other). Throws (and removes nothing) where
/// unsafeToClear says so.
void clearRunFolder(const std::string& dir);

/// `OUT/exit_status`: the exit code of the run's last end ("3 ..." after a
/// signal), written by rank 0, so that a job script sees the ranks' code
/// where the launcher reports its own (mpirun returns 1 when it was
/// signalled itself). Removed when a run starts.
std::string exitStatusPath(const std::string& dir);
/// Writes `code` and `why` on one line (best effort: a full disk may refuse).
void writeExitStatus(const std::string& dir, int code, const std::string& why);

/// Why a fresh run into `dir` holding `c` is refused, and the three ways on
/// (the text after "--out = DIR: " of the one-line error).
std::string occupiedRunFolderMessage(const std::string& dir, const RunFolderContents& c);

}  // namespace icedem
