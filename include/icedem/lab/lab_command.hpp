#pragma once
/// \file lab_command.hpp
/// `icedem lab` and `icedem calibrate` (docs/calibration.md). A specimen is
/// small and runs in one process; under mpirun every rank runs the same
/// specimen and rank 0 alone prints and writes.
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"

namespace icedem {

struct LabOptions {
  std::string specimen;  ///< tension, compression, bending, cantilever, waves, size
  std::string case_path;
  std::vector<std::string> overrides;
  std::string out_dir = "out/lab";
  std::string axis;         ///< x, y, z; empty: all three (tension, compression)
  double rate_scale = 1.0;  ///< multiplies the default loading rate
  bool json = false;
  std::vector<std::string> targets;  ///< calibrate: youngs=, compressive=, flexural=
};

/// The specimen names `icedem lab` accepts.
std::vector<std::string> labSpecimens();

/// Runs o.specimen on o.case_path, prints its results (text or --json),
/// writes OUT/lab_<name>.h5 and, with matplotlib, OUT/lab_<name>.png.
int commandLab(const LabOptions& o, const Communicator& comm);
/// Fits the micro-parameters to o.targets; prints the --set line, the TOML
/// snippet and the residual.
int commandCalibrate(const LabOptions& o, const Communicator& comm);

}  // namespace icedem
