/// \file lab_command.cpp
/// The `lab` and `calibrate` subcommands (lab_command.hpp).
#include "icedem/lab/lab_command.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "icedem/config.hpp"
#include "icedem/io/lab_file.hpp"
#include "icedem/lab/calibration.hpp"
#include "icedem/lab/specimens.hpp"

#ifndef ICEDEM_LAB_PLOT
#define ICEDEM_LAB_PLOT ""
#endif
#ifndef ICEDEM_LAB_PYTHON
#define ICEDEM_LAB_PYTHON "python3"
#endif

namespace icedem {
namespace {

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    o += ch;
  }
  return o + "\"";
}

int axisOf(const std::string& a) {
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  throw ConfigError("--axis", a, "expected x, y or z (or leave it out for all three)");
}

/// The PNG of a result file, by tools/icedem-lab-plot; a note where it
/// cannot be drawn (no matplotlib), never an error: the HDF5 file has it all.
std::string plotNote(const std::string& h5, const std::string& png) {
  const std::string tool = ICEDEM_LAB_PLOT;
  if (tool.empty() || !std::filesystem::exists(tool))
    return "no PNG: tools/icedem-lab-plot not found (plot " + h5 + " with it)";
  const std::string cmd = "env -u DISPLAY " + std::string(ICEDEM_LAB_PYTHON) + " '" + tool + "' '" +
                          h5 + "' --out '" + png + "' > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc == 0) return png;
  return "no PNG: " + std::string(ICEDEM_LAB_PYTHON) +
         " could not draw it (matplotlib and h5py missing?); the curve is in " + h5;
}

void printText(const LabResult& r, const std::string& file, const std::string& png) {
  std::printf("%s:\n", r.specimen.c_str());
  for (const auto& kv : r.values) std::printf("  %-34s %.5g\n", kv.first.c_str(), kv.second);
  std::printf("  %-34s %s\n  %-34s %s\n", "curve", file.c_str(), "plot", png.c_str());
}

std::string resultJson(const LabResult& r, const std::string& file, const std::string& png) {
  std::string o = "{\"specimen\": " + jsonString(r.specimen) + ", \"values\": {";
  for (size_t k = 0; k < r.values.size(); ++k)
    o += (k ? ", " : "") + jsonString(r.values[k].first) + ": " + jsonNumber(r.values[k].second);
  return o + "}, \"file\": " + jsonString(file) + ", \"plot\": " + jsonString(png) + "}";
}

}  // namespace

std::vector<std::string> labSpecimens() {
  return {"tension", "compression", "bending", "cantilever", "waves", "size"};
}

int commandLab(const LabOptions& o, const Communicator& comm) {
  bool known = false;
  for (const std::string& n : labSpecimens()) known = known || n == o.specimen;
  if (!known)
    throw ConfigError("specimen", o.specimen,
                      "expected tension, compression, bending, cantilever, waves or size");
  if (!o.axis.empty()) axisOf(o.axis);
  const Config c = loadConfig(o.case_path, o.overrides);
  if (!(o.rate_scale > 0.0 && o.rate_scale <= 100.0))
    throw ConfigError("--rate", jsonNumber(o.rate_scale),
                      "expected a factor in (0, 100] on the default loading rate (0.5: half)");
  LabSettings s;
  s.rate_scale = o.rate_scale;
  std::vector<LabResult> results;
  if (o.specimen == "tension" || o.specimen == "compression") {
    const bool comp = o.specimen == "compression";
    if (o.axis.empty()) {
      for (int a = 0; a < 3; ++a) results.push_back(uniaxialTest(c, a, comp, s));
    } else {
      results.push_back(uniaxialTest(c, axisOf(o.axis), comp, s));
    }
  } else if (o.specimen == "bending") {
    results.push_back(bendingTest(c, s));
  } else if (o.specimen == "cantilever") {
    results.push_back(cantileverTest(c, s));
  } else if (o.specimen == "waves") {
    results.push_back(waveTest(c, s));
  } else {
    results.push_back(sizeTest(c, s));
  }
  if (!comm.isRoot()) return 0;
  std::filesystem::create_directories(o.out_dir);
  std::string json = "{\"case\": " + jsonString(o.case_path) + ", \"results\": [";
  for (size_t k = 0; k < results.size(); ++k) {
    const LabResult& r = results[k];
    const std::string h5 = o.out_dir + "/lab_" + r.specimen + ".h5";
    writeLabFile(h5, r.specimen, r.values, r.curves, r.config_toml);
    const std::string png = plotNote(h5, o.out_dir + "/lab_" + r.specimen + ".png");
    if (o.json)
      json += (k ? ", " : "") + resultJson(r, h5, png);
    else
      printText(r, h5, png);
  }
  if (o.json) std::cout << json << "]}\n";
  return 0;
}

int commandCalibrate(const LabOptions& o, const Communicator& comm) {
  const Config c = loadConfig(o.case_path, o.overrides);
  const CalibrationTargets t = parseTargets(o.targets);
  LabSettings s;
  s.rate_scale = o.rate_scale;
  const CalibrationResult r = calibrate(c, t, s);
  if (!comm.isRoot()) return 0;
  if (o.json) {
    std::cout << "{\"case\": " << jsonString(o.case_path)
              << ", \"stiffness_key\": " << jsonString(r.stiffness_key)
              << ", \"stiffness\": " << jsonNumber(r.stiffness)
              << ", \"tensile_strength\": " << jsonNumber(r.tensile_strength)
              << ", \"cohesion\": " << jsonNumber(r.cohesion)
              << ", \"youngs\": " << jsonNumber(r.youngs)
              << ", \"compressive\": " << jsonNumber(r.compressive)
              << ", \"flexural\": " << jsonNumber(r.flexural)
              << ", \"residual\": " << jsonNumber(r.residual) << ", \"lab_runs\": " << r.lab_runs
              << ", \"set\": " << jsonString(r.setLine())
              << ", \"toml\": " << jsonString(r.tomlSnippet()) << "}\n";
    return 0;
  }
  for (const std::string& line : r.log) std::printf("%s\n", line.c_str());
  std::printf("\nfitted (%d lab runs), measured at the fit:\n", r.lab_runs);
  if (t.youngs > 0.0) std::printf("  youngs       %.4g Pa (target %.4g)\n", r.youngs, t.youngs);
  if (t.compressive > 0.0)
    std::printf("  compressive  %.4g Pa (target %.4g)\n", r.compressive, t.compressive);
  if (t.flexural > 0.0)
    std::printf("  flexural     %.4g Pa (target %.4g)\n", r.flexural, t.flexural);
  std::printf("  residual     %.3g (RMS relative misfit)\n\n%s\n\n%s", r.residual,
              r.setLine().c_str(), r.tomlSnippet().c_str());
  return 0;
}

}  // namespace icedem
