/// \file calibration.cpp
/// The calibration of calibration.hpp (docs/calibration.md §3).
#include "icedem/lab/calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "icedem/model_parameters.hpp"
#include "icedem/physics/timestep.hpp"

namespace icedem {
namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// What the strength targets measure: the compressive and flexural
/// strengths of the case with the given bond strengths.
struct StrengthProbe {
  const Config& base;
  const LabSettings& settings;
  bool compressive, flexural;
  int runs = 0;
  std::vector<std::string>* log;

  std::vector<double> operator()(double sigma_t, double cohesion) {
    Config c = base;
    c.bond.tensile_strength = sigma_t;
    c.bond.cohesion = cohesion;
    std::vector<double> y;
    std::string line = "lab: bond.tensile_strength " + fmt(sigma_t) + " Pa, bond.cohesion " +
                       fmt(cohesion) + " Pa ->";
    if (compressive) {
      y.push_back(uniaxialTest(c, 0, true, settings).value("strength"));
      ++runs;
      line += " compressive " + fmt(y.back()) + " Pa";
    }
    if (flexural) {
      y.push_back(bendingTest(c, settings).value("flexural_strength"));
      ++runs;
      line += " flexural " + fmt(y.back()) + " Pa";
    }
    log->push_back(line);
    return y;
  }
};

/// The largest relative misfit: the stopping test (each target met).
double worstMisfit(const std::vector<double>& y, const std::vector<double>& t) {
  double w = 0.0;
  for (size_t k = 0; k < y.size(); ++k) w = std::max(w, std::fabs(y[k] / t[k] - 1.0));
  return w;
}

double relMisfit(const std::vector<double>& y, const std::vector<double>& t) {
  double s = 0.0;
  for (size_t k = 0; k < y.size(); ++k) s += (y[k] / t[k] - 1.0) * (y[k] / t[k] - 1.0);
  return y.empty() ? 0.0 : std::sqrt(s / static_cast<double>(y.size()));
}

}  // namespace

CalibrationTargets parseTargets(const std::vector<std::string>& items) {
  CalibrationTargets t;
  for (const std::string& it : items) {
    const size_t eq = it.find('=');
    const std::string key = eq == std::string::npos ? it : it.substr(0, eq);
    double v = 0.0;
    bool ok = eq != std::string::npos;
    if (ok) {
      const std::string num = it.substr(eq + 1);
      char* end = nullptr;
      v = std::strtod(num.c_str(), &end);
      ok = !num.empty() && end && *end == '\0' && std::isfinite(v) && v > 0.0;
    }
    double* slot = key == "youngs"        ? &t.youngs
                   : key == "compressive" ? &t.compressive
                   : key == "flexural"    ? &t.flexural
                                          : nullptr;
    if (!ok || !slot)
      throw ConfigError("--target", it,
                        "expected youngs=PA, compressive=PA or flexural=PA with a value > 0 in "
                        "Pa (e.g. --target compressive=2.3e6)");
    *slot = v;
  }
  if (t.youngs <= 0.0 && t.compressive <= 0.0 && t.flexural <= 0.0)
    throw ConfigError("--target", "(none)",
                      "expected at least one of youngs=PA, compressive=PA, flexural=PA");
  return t;
}

std::string CalibrationResult::setLine() const {
  return "--set " + stiffness_key + "=" + fmt(stiffness) +
         " --set bond.tensile_strength=" + fmt(tensile_strength) +
         " --set bond.cohesion=" + fmt(cohesion);
}

std::string CalibrationResult::tomlSnippet() const {
  const std::string key = stiffness_key.substr(stiffness_key.find('.') + 1);
  return "[ice]\n" + key + " = " + fmt(stiffness) +
         (key == "normal_stiffness" ? "   # [N/m] fitted by icedem calibrate\n"
                                    : "   # [Pa] fitted by icedem calibrate\n") +
         "\n[bond]\ntensile_strength = " + fmt(tensile_strength) +
         "   # [Pa] fitted by icedem calibrate\ncohesion = " + fmt(cohesion) +
         "   # [Pa] fitted by icedem calibrate\n";
}

CalibrationResult calibrate(const Config& c, const CalibrationTargets& t, const LabSettings& s,
                            double tolerance, int max_iterations) {
  CalibrationResult r;
  Config cur = c;
  const bool by_kn = c.ice.normal_stiffness > 0.0;
  r.stiffness_key = by_kn ? "ice.normal_stiffness" : "ice.youngs_modulus";
  const double radius = 0.5 * c.ice.diameter;
  LabSettings elastic = s;
  elastic.elastic_only = true;
  auto setModulus = [&](Config& k, double e_in) {
    if (by_kn)
      k.ice.normal_stiffness = e_in * M_PI * radius / 2.0;  // eq. 6 inverted: kn = pi E r / 2
    else
      k.ice.youngs_modulus = e_in;
  };

  // 1. Stiffness: every stiffness of the lattice is proportional to Kn (the
  // ratios alpha, lambda stay), so E_eff / E_input is one number.
  if (t.youngs > 0.0) {
    const LabResult e = uniaxialTest(cur, 0, false, elastic);
    ++r.lab_runs;
    const double ratio = e.value("youngs_modulus") / e.value("youngs_modulus_input");
    setModulus(cur, t.youngs / ratio);
    r.log.push_back("lab: E_input " + fmt(e.value("youngs_modulus_input")) + " Pa -> E_eff " +
                    fmt(e.value("youngs_modulus")) + " Pa (x" + fmt(ratio) + ")");
  }

  // 2. Strengths: y = J x (x = (sigma_t, c)), J fitted by least squares to
  // the last three lab points, solved for the targets, re-measured there.
  std::vector<double> target;
  if (t.compressive > 0.0) target.push_back(t.compressive);
  if (t.flexural > 0.0) target.push_back(t.flexural);
  double st = c.bond.tensile_strength, co = c.bond.cohesion;
  std::vector<double> y_fit;
  if (!target.empty()) {
    StrengthProbe probe{cur, s, t.compressive > 0.0, t.flexural > 0.0, 0, &r.log};
    if (target.size() == 1) {
      // One strength, two parameters: keep their ratio, fit the scale (the
      // response to a common scale of both strengths is proportional to it).
      for (int it = 0; it <= max_iterations; ++it) {
        y_fit = probe(st, co);
        if (worstMisfit(y_fit, target) < tolerance || it == max_iterations) break;
        const double k = target[0] / y_fit[0];
        st *= k;
        co *= k;
      }
    } else {
      std::vector<Eigen::Vector2d> xs;
      std::vector<std::vector<double>> ys;
      const double design[3][2] = {{1.0, 1.0}, {1.15, 1.0}, {1.0, 1.15}};
      for (const auto& dsg : design) {
        xs.emplace_back(st * dsg[0], co * dsg[1]);
        ys.push_back(probe(xs.back()[0], xs.back()[1]));
      }
      for (int it = 0; it < max_iterations; ++it) {
        const size_t m = 3, first = xs.size() - m;
        Eigen::MatrixXd a(m, 2);
        Eigen::Matrix2d jac;
        for (size_t k = 0; k < m; ++k) a.row(static_cast<int>(k)) = xs[first + k].transpose();
        for (int row = 0; row < 2; ++row) {
          Eigen::VectorXd b(m);
          for (size_t k = 0; k < m; ++k)
            b[static_cast<int>(k)] = ys[first + k][static_cast<size_t>(row)];
          jac.row(row) = a.colPivHouseholderQr().solve(b).transpose();
        }
        Eigen::Vector2d x = jac.colPivHouseholderQr().solve(Eigen::Vector2d(target[0], target[1]));
        // A relation that cannot be inverted there: stay within a factor 3.
        for (int q = 0; q < 2; ++q) {
          const double ref = q == 0 ? c.bond.tensile_strength : c.bond.cohesion;
          x[q] = std::min(std::max(x[q], ref / 3.0), ref * 3.0 * (it + 1));
        }
        xs.push_back(x);
        ys.push_back(probe(x[0], x[1]));
        if (worstMisfit(ys.back(), target) < tolerance) break;
      }
      st = xs.back()[0];
      co = xs.back()[1];
      y_fit = ys.back();
    }
    r.lab_runs += probe.runs;
  }
  cur.bond.tensile_strength = st;
  cur.bond.cohesion = co;

  // The fit, measured: every given target at the fitted parameters.
  std::vector<double> meas, tgt;
  if (t.youngs > 0.0) {
    r.youngs = uniaxialTest(cur, 0, false, elastic).value("youngs_modulus");
    ++r.lab_runs;
    meas.push_back(r.youngs);
    tgt.push_back(t.youngs);
  }
  size_t k = 0;
  if (t.compressive > 0.0) {
    r.compressive = y_fit[k++];
    meas.push_back(r.compressive);
    tgt.push_back(t.compressive);
  }
  if (t.flexural > 0.0) {
    r.flexural = y_fit[k++];
    meas.push_back(r.flexural);
    tgt.push_back(t.flexural);
  }
  r.residual = relMisfit(meas, tgt);
  r.tensile_strength = st;
  r.cohesion = co;
  r.stiffness = by_kn ? cur.ice.normal_stiffness : cur.ice.youngs_modulus;
  r.fitted = cur;
  return r;
}

}  // namespace icedem
