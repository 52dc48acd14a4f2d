#pragma once
/// \file lab_file.hpp
/// The file a virtual laboratory test writes (docs/output-format.md, "Lab
/// results"): its results as attributes of /results, each curve a group of
/// 1-D datasets under /curves, the specimen's configuration as text.
#include <string>
#include <utility>
#include <vector>

namespace icedem {

/// One recorded curve: named columns (unit in the name: stress_Pa), rows of samples.
struct LabCurve {
  std::string name;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

/// Writes `path` (truncating) on the calling process alone (serial HDF5).
/// Throws OutputError with HDF5's innermost message.
void writeLabFile(const std::string& path, const std::string& specimen,
                  const std::vector<std::pair<std::string, double>>& results,
                  const std::vector<LabCurve>& curves, const std::string& config_toml);

}  // namespace icedem
