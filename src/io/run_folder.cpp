#include "icedem/io/run_folder.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "icedem/io/checkpoint.hpp"
#include "icedem/io/snapshot.hpp"

namespace icedem {
namespace fs = std::filesystem;

namespace {

/// `name` without the `.tmp` of an unfinished write: the writers' own name
/// tests then count a killed write as a result too.
std::string finishedName(const std::string& name) {
  const std::string tmp = ".tmp";
  const bool unfinished =
      name.size() > tmp.size() && name.compare(name.size() - tmp.size(), tmp.size(), tmp) == 0;
  return unfinished ? name.substr(0, name.size() - tmp.size()) : name;
}

/// Files of `dir` (none when it is absent) that `is_name` claims, finished or not.
std::vector<fs::path> matching(const fs::path& dir, bool (*is_name)(const std::string&)) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (is_name(finishedName(e.path().filename().string()))) out.push_back(e.path());
  }
  return out;
}

bool isSnapshot(const std::string& name) { return SnapshotWriter::isFileName(name); }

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
  c.checkpoints =
      static_cast<int64_t>(matching(d / "checkpoints", &CheckpointWriter::isFileName).size());
  c.snapshots = static_cast<int64_t>(matching(d / "snapshots", isSnapshot).size());
  c.xdmf = fs::exists(d / "snapshots.xdmf", ec);
  return c;
}

std::string unsafeToClear(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(d, ec);
  for (const char* sub : {"checkpoints", "snapshots"}) {
    const fs::path p = d / sub;
    if (!fs::is_symlink(p, ec)) continue;
    const fs::path target = fs::weakly_canonical(p, ec);
    // Inside the run folder a link deletes nothing of anyone else.
    const auto rel = target.lexically_relative(root);
    if (!ec && !rel.empty() && *rel.begin() != "..") continue;
    return (p.string() + " is a symbolic link to " + target.string() +
            ", outside the run folder: --overwrite deletes files inside the run folder only; "
            "remove the link, or clear or choose the folder yourself");
  }
  return std::string();
}

std::string exitStatusPath(const std::string& dir) {
  return (fs::path(dir) / "exit_status").string();
}

void writeExitStatus(const std::string& dir, int code, const std::string& why) {
  const std::string path = exitStatusPath(dir);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return;
  const bool ok = std::fprintf(f, "%d %s\n", code, why.c_str()) > 0;
  // A status that could not be written whole is no status (a full disk).
  if ((std::fclose(f) != 0 || !ok)) std::remove(path.c_str());
}

void clearRunFolder(const std::string& dir) {
  const std::string unsafe = unsafeToClear(dir);
  if (!unsafe.empty()) throw std::runtime_error(unsafe);
  const fs::path d(dir);
  std::vector<fs::path> doomed = matching(d / "checkpoints", &CheckpointWriter::isFileName);
  for (const fs::path& p : matching(d / "snapshots", isSnapshot)) doomed.push_back(p);
  for (const char* name : {"history.h5", "history.h5.reserve", "snapshots.xdmf", "exit_status"}) {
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
