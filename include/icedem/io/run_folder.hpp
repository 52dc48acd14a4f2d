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

/// Removes the run results of `dir` (the files listed above, none other).
void clearRunFolder(const std::string& dir);

/// Why a fresh run into `dir` holding `c` is refused, and the three ways on
/// (the text after "--out = DIR: " of the one-line error).
std::string occupiedRunFolderMessage(const std::string& dir, const RunFolderContents& c);

}  // namespace icedem
