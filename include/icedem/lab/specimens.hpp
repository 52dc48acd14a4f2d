#pragma once
/// \file specimens.hpp
/// The virtual laboratory's specimens (docs/calibration.md §2): each builds
/// a LabRig from a case, loads it quasi-statically (or with a pulse), and
/// returns its named results and curves. Sizes are in lattice sites of the
/// case's element; thicknesses are the case's layers unless stated.
#include <string>
#include <utility>
#include <vector>

#include "icedem/config.hpp"
#include "icedem/io/lab_file.hpp"

namespace icedem {

struct LabSettings {
  /// Multiplies every specimen's default loading rate (0.5 halves it: the
  /// quasi-static check).
  double rate_scale = 1.0;
  /// Uniaxial tests stop at 60 % of the estimated failure strain (the
  /// elastic constants only, no strength).
  bool elastic_only = false;
  /// Cross-section of the uniaxial specimens, lattice sites across (rows or
  /// columns) and, for the tension strips, layers (0: the case's).
  int width_sites = 6;
  int layers = 0;
  /// Sites along the loading axis of the uniaxial specimens.
  int length_sites = 24;
};

struct LabResult {
  std::string specimen;  ///< e.g. "tension_x"
  std::vector<std::pair<std::string, double>> values;
  std::vector<LabCurve> curves;
  std::string config_toml;  ///< the specimen's configuration
  /// The value of `key`; throws std::out_of_range when absent.
  double value(const std::string& key) const;
  void add(const std::string& key, double v) { values.emplace_back(key, v); }
};

/// Uniaxial tension or compression along axis 0 (x), 1 (y) or 2 (z)
/// between frictionless platens (the loaded faces move along the axis only).
/// Tension: a strip of the sheet (its layers, width_sites across,
/// length_sites long; along z a 6 x 6 column of 18 layers). Compression: a
/// prism of width_sites rows square, 2.5 times as long (no buckling).
LabResult uniaxialTest(const Config& c, int axis, bool compression, const LabSettings& s);
/// Three-point bending of a beam of the ice thickness along x.
LabResult bendingTest(const Config& c, const LabSettings& s);
/// A clamped beam of the ice thickness along x under a small tip load.
LabResult cantileverTest(const Config& c, const LabSettings& s);
/// P wave in a bar and in-plane S (SH0) wave in a plate from a velocity pulse.
LabResult waveTest(const Config& c, const LabSettings& s);
/// Uniaxial compression and tension (x) of one physical specimen at three
/// element sizes (D, 0.75 D, 0.5 D).
LabResult sizeTest(const Config& c, const LabSettings& s);

}  // namespace icedem
