#include "icedem/io/run_folder.hpp"

#include <filesystem>
#include <regex>
#include <system_error>
#include <vector>

namespace icedem {
namespace fs = std::filesystem;

namespace {

const std::regex& checkpointName() {
  static const std::regex r("ckpt_[0-9]{12}\\.h5(\\.tmp)?");
  return r;
}
const std::regex& snapshotName() {
  static const std::regex r("snap_[0-9]{6,}\\.h5(\\.tmp)?");
  return r;
}

/// Files of `dir` whose names match `pattern` (none when `dir` is absent).
std::vector<fs::path> matching(const fs::path& dir, const std::regex& pattern) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (std::regex_match(e.path().filename().string(), pattern)) out.push_back(e.path());
  }
  return out;
}

std::string plural(int64_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

std::string RunFolderContents::describe() const {
  std::string s;
  auto add = [&s](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
  if (history) add("history.h5");
  if (checkpoints > 0) add(plural(checkpoints, "checkpoint"));
  if (snapshots > 0) add(plural(snapshots, "snapshot"));
  if (xdmf) add("snapshots.xdmf");
  return s;
}

RunFolderContents inspectRunFolder(const std::string& dir) {
  RunFolderContents c;
  const fs::path d(dir);
  std::error_code ec;
  c.history = fs::exists(d / "history.h5", ec);
  c.checkpoints = static_cast<int64_t>(matching(d / "checkpoints", checkpointName()).size());
  c.snapshots = static_cast<int64_t>(matching(d / "snapshots", snapshotName()).size());
  c.xdmf = fs::exists(d / "snapshots.xdmf", ec);
  return c;
}

void clearRunFolder(const std::string& dir) {
  const fs::path d(dir);
  std::vector<fs::path> doomed = matching(d / "checkpoints", checkpointName());
  for (const fs::path& p : matching(d / "snapshots", snapshotName())) doomed.push_back(p);
  for (const char* name : {"history.h5", "snapshots.xdmf"}) {
    std::error_code ec;
    if (fs::exists(d / name, ec)) doomed.push_back(d / name);
  }
  for (const fs::path& p : doomed) fs::remove(p);  // throws with the path on failure
}

std::string occupiedRunFolderMessage(const std::string& dir, const RunFolderContents& c) {
  const std::string resume =
      c.checkpoints > 0 ? "continue that run with --restart " + dir + ", " : std::string();
  return "already holds the results of a run (" + c.describe() +
         "); a new run would replace them: choose another --out, " + resume +
         "or pass --overwrite to replace them";
}

}  // namespace icedem
