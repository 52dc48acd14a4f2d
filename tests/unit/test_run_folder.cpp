// RunFolder (include/icedem/io/run_folder.hpp): which files count as a run's
// results, and that clearing removes exactly those. A fresh run refuses a
// folder with results unless --overwrite; the whole-program check of that is
// the `refusals` scenario of tests/mpi/checkpoint_restart.py.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "icedem/io/run_folder.hpp"

using namespace icedem;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("icedem_run_folder_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(RunFolder, MissingOrForeignFilesOnlyIsEmpty) {
  const fs::path d = freshDir("foreign");
  EXPECT_TRUE(inspectRunFolder(d.string()).empty());  // no folder at all
  touch(d / "notes.txt");
  touch(d / "checkpoints" / "ckpt_12.h5");        // not 12 digits: not ours
  touch(d / "snapshots" / "snapshot_000001.h5");  // not snap_<index>.h5
  EXPECT_TRUE(inspectRunFolder(d.string()).empty());
  fs::remove_all(d);
}

TEST(RunFolder, CountsResultsIncludingUnfinishedWrites) {
  const fs::path d = freshDir("count");
  touch(d / "history.h5");
  touch(d / "checkpoints" / "ckpt_000000000050.h5");
  touch(d / "checkpoints" / "ckpt_000000000100.h5.tmp");  // a killed write is a result too
  touch(d / "snapshots" / "snap_000000.h5");
  touch(d / "snapshots.xdmf");
  const RunFolderContents c = inspectRunFolder(d.string());
  EXPECT_TRUE(c.history);
  EXPECT_EQ(c.checkpoints, 2);
  EXPECT_EQ(c.snapshots, 1);
  EXPECT_TRUE(c.xdmf);
  EXPECT_EQ(c.describe(), "history.h5, 2 checkpoints, 1 snapshot, snapshots.xdmf");
  const std::string msg = occupiedRunFolderMessage(d.string(), c);
  EXPECT_NE(msg.find("--restart " + d.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("--overwrite"), std::string::npos) << msg;
  fs::remove_all(d);
}

TEST(RunFolder, NoRestartAdviceWithoutCheckpoints) {
  RunFolderContents c;
  c.history = true;
  const std::string msg = occupiedRunFolderMessage("out/x", c);
  EXPECT_EQ(msg.find("--restart"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--overwrite"), std::string::npos) << msg;
}

TEST(RunFolder, ClearRemovesResultsAndNothingElse) {
  const fs::path d = freshDir("clear");
  touch(d / "history.h5");
  touch(d / "checkpoints" / "ckpt_000000000050.h5");
  touch(d / "snapshots" / "snap_000003.h5.tmp");
  touch(d / "snapshots.xdmf");
  touch(d / "notes.txt");
  touch(d / "checkpoints" / "README");
  clearRunFolder(d.string());
  EXPECT_TRUE(inspectRunFolder(d.string()).empty());
  EXPECT_TRUE(fs::exists(d / "notes.txt"));
  EXPECT_TRUE(fs::exists(d / "checkpoints" / "README"));
  fs::remove_all(d);
}
