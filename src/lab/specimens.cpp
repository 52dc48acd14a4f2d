/// \file specimens.cpp
/// The specimens of specimens.hpp. Loading rates are set from the
/// specimen's own wave transit time or first period (computed with the
/// homogenised stiffness), so that "quasi-static" means the same number of
/// transits for every element size and stiffness: tension reaches its
/// estimated failure strain in 40 transits of the longitudinal wave,
/// compression its larger estimate in 20, a beam its failure deflection in
/// 5 periods of its first mode. `LabSettings::rate_scale` scales them all;
/// the quasi-static check halves it (docs/calibration.md §2).
#include "icedem/lab/specimens.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "icedem/lab/homogenisation.hpp"
#include "icedem/lab/lab_rig.hpp"
#include "icedem/model_parameters.hpp"

namespace icedem {

double LabResult::value(const std::string& key) const {
  for (const auto& kv : values)
    if (kv.first == key) return kv.second;
  throw std::out_of_range("lab result " + specimen + " has no value " + key);
}

namespace {

constexpr int kPeriod[3] = {1, 2, 2};  ///< lattice period along x, y, z in sites
constexpr int kOther[3][2] = {{1, 2}, {0, 2}, {0, 1}};
constexpr long kMaxSteps = 4000000;  ///< a guard against a test that never ends
const char kAxisName[3] = {'x', 'y', 'z'};

/// Site spacing along an axis: D, D sqrt(3)/2, D sqrt(2/3).
double spacing(int axis, double d) {
  const double s[3] = {d, d * std::sqrt(3.0) / 2.0, d * std::sqrt(2.0 / 3.0)};
  return s[axis];
}

/// 0 to 1 with zero slope at both ends over [0, tr]: the start of a loading
/// that excites the specimen's modes as little as a smooth start can.
double smoothRamp(double t, double tr) {
  if (t >= tr) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / tr));
}

/// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return 0.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double den = n * sxx - sx * sx;
  return den != 0.0 ? (n * sxy - sx * sy) / den : 0.0;
}

/// Lattice site of every particle of a rig.
std::vector<std::array<int, 3>> sites(const LabRig& rig) {
  std::vector<std::array<int, 3>> out(static_cast<size_t>(rig.count()));
  for (int i = 0; i < rig.count(); ++i) {
    auto& s = out[static_cast<size_t>(i)];
    rig.siteOf(i, s[0], s[1], s[2]);
  }
  return out;
}

/// Particles whose site lies in [lo, hi] along each axis.
std::vector<int> box(const std::vector<std::array<int, 3>>& site, std::array<int, 3> lo,
                     std::array<int, 3> hi) {
  std::vector<int> out;
  for (size_t i = 0; i < site.size(); ++i) {
    bool in = true;
    for (int a = 0; a < 3; ++a)
      in = in && site[i][static_cast<size_t>(a)] >= lo[static_cast<size_t>(a)] &&
           site[i][static_cast<size_t>(a)] <= hi[static_cast<size_t>(a)];
    if (in) out.push_back(static_cast<int>(i));
  }
  return out;
}

constexpr int kAll = 1 << 29;

LabResult specimenResult(const std::string& name, const LabRig& rig) {
  LabResult r;
  r.specimen = name;
  r.config_toml = toTomlString(rig.config());
  r.add("particles", rig.count());
  r.add("bonds", static_cast<double>(rig.bondsInitial()));
  r.add("time_step", rig.dt());
  r.add("element_diameter", rig.config().ice.diameter);
  r.add("youngs_modulus_input", rig.model().youngs_modulus);
  return r;
}

}  // namespace

LabResult uniaxialTest(const Config& c, int axis, bool compression, const LabSettings& s) {
  const ModelParameters m0 = deriveModel(c);
  const int layers = s.layers > 0 ? s.layers : m0.layers;
  std::array<int, 3> n{};
  const double d = c.ice.diameter;
  if (compression) {
    // A prism of square cross-section (side: width_sites rows), 2.5 times
    // as long: stocky enough not to buckle (a strip of the sheet's 2 layers
    // buckles out of plane below its crushing strength), as in the paper's
    // ref. 51 tests. Its layers are its own, not the sheet's.
    const double side = s.width_sites * spacing(1, d);
    for (int a = 0; a < 3; ++a)
      n[static_cast<size_t>(a)] = std::max(2, static_cast<int>(std::lround(side / spacing(a, d))));
    n[static_cast<size_t>(axis)] =
        std::max(6, static_cast<int>(std::lround(2.5 * side / spacing(axis, d))));
  } else if (axis == 2) {
    n = {s.width_sites, s.width_sites, std::max(12, (s.length_sites * 3) / 4)};
  } else {
    // A strip of the sheet: its layers, width_sites across, length_sites long.
    const int other = axis == 0 ? 1 : 0;
    n[static_cast<size_t>(axis)] =
        axis == 0 ? s.length_sites
                  : 2 * static_cast<int>(std::lround(s.length_sites / std::sqrt(3.0)));
    n[static_cast<size_t>(other)] = s.width_sites;
    n[2] = layers;
  }
  LabRig rig(c, n[0], n[1], n[2]);
  const ModelParameters& m = rig.model();
  const auto site = sites(rig);
  const int na = n[static_cast<size_t>(axis)], p = kPeriod[axis];
  auto along = [&](int lo, int hi) {
    std::array<int, 3> a{-kAll, -kAll, -kAll}, b{kAll, kAll, kAll};
    a[static_cast<size_t>(axis)] = lo;
    b[static_cast<size_t>(axis)] = hi;
    return box(site, a, b);
  };
  const std::vector<int> low = along(0, 0), high = along(na - 1, na - 1);
  const int g_low = rig.addGrip(low, 1u << axis), g_high = rig.addGrip(high, 1u << axis);
  // Gauge sections a lattice period thick at a quarter and three quarters of
  // the length: the strain of the middle half, away from the platens.
  const int i1 = na / 4, i2 = std::max(i1 + p, (3 * na) / 4 - p);
  const std::vector<int> sec1 = along(i1, i1 + p - 1), sec2 = along(i2, i2 + p - 1);
  const int lat = axis == 0 ? 1 : 0, pl = kPeriod[lat], nl = n[static_cast<size_t>(lat)];
  auto lateral = [&](int lo, int hi) {
    std::array<int, 3> a{-kAll, -kAll, -kAll}, b{kAll, kAll, kAll};
    a[static_cast<size_t>(axis)] = i1;
    b[static_cast<size_t>(axis)] = i2 + p - 1;
    a[static_cast<size_t>(lat)] = lo;
    b[static_cast<size_t>(lat)] = hi;
    return box(site, a, b);
  };
  const std::vector<int> side1 = lateral(0, pl - 1), side2 = lateral(nl - pl, nl - 1);

  const BarStiffness bar = barStiffness(m, axis, n[static_cast<size_t>(kOther[axis][0])],
                                        n[static_cast<size_t>(kOther[axis][1])], compression);
  const BulkModuli bulk = bulkModuli(m);
  const double area = bar.area;
  const double gauge0 = rig.meanPosition(sec2, axis, true) - rig.meanPosition(sec1, axis, true);
  const double width0 = rig.meanPosition(side2, lat, true) - rig.meanPosition(side1, lat, true);
  const double length0 = rig.meanPosition(high, axis, true) - rig.meanPosition(low, axis, true);

  // Rate: the failure strain estimate (bond strength over the homogenised
  // modulus; 10x in compression, where the contacts' chains carry load after
  // the bonds have failed) in 40 (20) transits of the bar wave.
  const double c_bar = std::sqrt(bar.youngs / bulk.density);
  const double transit = length0 / c_bar;
  const double strength = std::max(c.bond.tensile_strength, compression ? c.bond.cohesion : 0.0);
  const double eps_ref = strength / bar.youngs * (compression ? 10.0 : 1.0);
  const double n_transits = (compression ? 20.0 : 40.0) / s.rate_scale;
  const double rate = eps_ref / (n_transits * transit);
  const double v0 = rate * length0;
  const double t_ramp = 4.0 * transit;
  const double sign = compression ? -1.0 : 1.0;
  const double eps_stop = (s.elastic_only ? 0.6 : 8.0) * eps_ref;
  const long every = std::max(1L, static_cast<long>(eps_ref / rate / rig.dt() / 500.0));

  LabCurve curve;
  curve.name = std::string(compression ? "compression_" : "tension_") + kAxisName[axis];
  curve.columns = {"time_s",         "grip_displacement_m", "grip_strain",  "gauge_strain",
                   "lateral_strain", "stress_Pa",           "bond_failures"};
  double peak = 0.0;
  size_t peak_row = 0;
  bool peak_reached = false;
  for (long k = 0; k < kMaxSteps; ++k) {
    const double v = sign * v0 * smoothRamp(rig.time() + 0.5 * rig.dt(), t_ramp);
    Vec3 vel{0.0, 0.0, 0.0};
    (axis == 0 ? vel.x : (axis == 1 ? vel.y : vel.z)) = v;
    rig.setGripVelocity(g_high, vel);
    rig.step();
    if ((k + 1) % every != 0) continue;
    const Vec3 fl = rig.gripForce(g_low), fh = rig.gripForce(g_high);
    const double fa = axis == 0 ? fl.x - fh.x : (axis == 1 ? fl.y - fh.y : fl.z - fh.z);
    const double stress = 0.5 * fa / area;
    const Vec3 u = rig.gripDisplacement(g_high);
    const double ua = axis == 0 ? u.x : (axis == 1 ? u.y : u.z);
    const double gauge =
        (rig.meanPosition(sec2, axis) - rig.meanPosition(sec1, axis)) / gauge0 - 1.0;
    const double side =
        (rig.meanPosition(side2, lat) - rig.meanPosition(side1, lat)) / width0 - 1.0;
    curve.rows.push_back(
        {rig.time(), ua, ua / length0, gauge, side, stress, static_cast<double>(rig.failures())});
    if (sign * stress > peak) {
      peak = sign * stress;
      peak_row = curve.rows.size() - 1;
    }
    const double strain = sign * ua / length0;
    if (strain >= eps_stop) break;  // no peak within 8 estimates: strength not reached
    // Past the peak: half the load gone, or 1.5 times its strain with a tenth
    // gone (the residual plateau of a broken specimen says nothing more).
    const double at_peak = sign * curve.rows[peak_row][2];
    if (!s.elastic_only && strain > 0.2 * eps_ref && curve.rows.size() > peak_row + 20 &&
        (sign * stress < 0.5 * peak || (strain > 1.5 * at_peak && sign * stress < 0.9 * peak))) {
      peak_reached = true;
      break;
    }
  }
  // Elastic constants: the loading branch between 10 % and 50 % of the peak
  // (30 % to 95 % of the largest stress when only the elastic part is run),
  // after the smooth start.
  const double lo = s.elastic_only ? 0.3 : 0.1, hi = s.elastic_only ? 0.95 : 0.5;
  std::vector<double> eg, egrip, el, sg;
  for (size_t k = 0; k <= peak_row && k < curve.rows.size(); ++k) {
    const auto& r = curve.rows[k];
    if (r[0] < t_ramp || sign * r[5] < lo * peak || sign * r[5] > hi * peak) continue;
    eg.push_back(r[3]);
    egrip.push_back(r[2]);
    el.push_back(r[4]);
    sg.push_back(r[5]);
  }
  LabResult res = specimenResult(curve.name, rig);
  res.add("length", length0);
  res.add("area", area);
  res.add("youngs_modulus", slope(eg, sg));
  res.add("youngs_modulus_grip", slope(egrip, sg));
  res.add("youngs_modulus_bar", bar.youngs);
  res.add("youngs_modulus_bulk", compression ? bulk.compression[axis] : bulk.youngs[axis]);
  res.add("poisson_ratio", -slope(eg, el));
  res.add("poisson_ratio_bulk", bulk.poisson[axis][lat]);
  if (!s.elastic_only) {
    // The largest stress; peak_reached 0: the load was still rising at the
    // strain limit, so the strength is at least this.
    res.add("strength", peak);
    res.add("peak_reached", peak_reached ? 1.0 : 0.0);
    res.add("strain_at_peak", curve.rows.empty() ? 0.0 : sign * curve.rows[peak_row][3]);
  }
  res.add("strain_rate", rate);
  res.add("bond_failures", static_cast<double>(rig.failures()));
  res.add("steps", static_cast<double>(rig.stepIndex()));
  res.curves.push_back(std::move(curve));
  return res;
}

LabResult bendingTest(const Config& c, const LabSettings& s) {
  const ModelParameters m0 = deriveModel(c);
  const int nz = s.layers > 0 ? s.layers : m0.layers;
  const int nx = s.length_sites + 8, ny = 4;
  LabRig rig(c, nx, ny, nz);
  const ModelParameters& m = rig.model();
  const auto site = sites(rig);
  const double d = c.ice.diameter;
  // Supports and nose are lines across the width at one x each: a column of
  // the lattice zigzags over D/2 (odd rows are offset), and two support
  // lines D/2 apart would hold the beam's rotation there (nearly a clamp:
  // 2.4 times the simply supported stiffness on the demo's beam).
  const ParticleStore& st = rig.state();
  auto line = [&](int layer, double x) {
    std::vector<int> out;
    for (int i = 0; i < rig.count(); ++i)
      if (site[static_cast<size_t>(i)][2] == layer &&
          std::fabs(st.x0[static_cast<size_t>(i)] - x) < 0.25 * d)
        out.push_back(i);
    return out;
  };
  double xmin = 1e300;
  for (int i = 0; i < rig.count(); ++i)
    if (site[static_cast<size_t>(i)][2] == 0) xmin = std::min(xmin, st.x0[static_cast<size_t>(i)]);
  const double x1 = xmin + d, x2 = xmin + (nx - 2) * d;
  const std::vector<int> sup1 = line(0, x1), sup2 = line(0, x2),
                         load = line(nz - 1, 0.5 * (x1 + x2));
  // Rollers: the supports and the loading nose hold z only.
  const int g1 = rig.addGrip(sup1, kGripZ), g2 = rig.addGrip(sup2, kGripZ);
  const int gl = rig.addGrip(load, kGripZ);
  const double span = rig.meanPosition(sup2, 0, true) - rig.meanPosition(sup1, 0, true);
  const double b = ny * spacing(1, d), h = nz * spacing(2, d);
  const double inom = b * h * h * h / 12.0;
  const BarStiffness bar = barStiffness(m, 0, ny, nz, false);
  const BulkModuli bulk = bulkModuli(m);
  const double ei = bar.bending[1];
  const double omega1 = (M_PI / span) * (M_PI / span) * std::sqrt(ei / (bulk.density * b * h));
  const double period = 2.0 * M_PI / omega1;
  const double e_bend = ei / inom;
  const double defl_ref = c.bond.tensile_strength * span * span / (6.0 * e_bend * h);
  const double v0 = defl_ref / (5.0 / s.rate_scale * period);
  const long every = std::max(1L, static_cast<long>(defl_ref / v0 / rig.dt() / 500.0));

  LabCurve curve;
  curve.name = "bending";
  curve.columns = {"time_s",        "deflection_m", "load_N",    "flexural_stress_Pa",
                   "bond_failures", "nose_load_N",  "reaction_N"};
  bool peak_reached = false;
  double peak = 0.0;
  size_t peak_row = 0;
  for (long k = 0; k < kMaxSteps; ++k) {
    rig.setGripVelocity(gl, {0.0, 0.0, -v0 * smoothRamp(rig.time() + 0.5 * rig.dt(), period)});
    rig.step();
    if ((k + 1) % every != 0) continue;
    const double nose = rig.gripForce(gl).z;
    const double reaction = -rig.gripForce(g1).z - rig.gripForce(g2).z;
    const double f = 0.5 * (nose + reaction);
    const double defl = -rig.gripDisplacement(gl).z;
    const double stress = 1.5 * f * span / (b * h * h);
    curve.rows.push_back(
        {rig.time(), defl, f, stress, static_cast<double>(rig.failures()), nose, reaction});
    if (f > peak) {
      peak = f;
      peak_row = curve.rows.size() - 1;
    }
    if (defl > 8.0 * defl_ref) break;
    const double at_peak = curve.rows[peak_row][1];
    if (defl > 0.2 * defl_ref && curve.rows.size() > peak_row + 20 &&
        (f < 0.5 * peak || (defl > 1.5 * at_peak && f < 0.9 * peak))) {
      peak_reached = true;
      break;
    }
  }
  std::vector<double> xs, ys;
  for (size_t k = 0; k <= peak_row && k < curve.rows.size(); ++k) {
    const auto& r = curve.rows[k];
    if (r[0] < period || r[2] < 0.1 * peak || r[2] > 0.5 * peak) continue;
    xs.push_back(r[1]);
    ys.push_back(r[2]);
  }
  LabResult res = specimenResult("bending", rig);
  res.add("span", span);
  res.add("width", b);
  res.add("thickness", h);
  res.add("flexural_strength", 1.5 * peak * span / (b * h * h));
  res.add("peak_load", peak);
  res.add("peak_reached", peak_reached ? 1.0 : 0.0);
  res.add("deflection_at_peak", curve.rows.empty() ? 0.0 : curve.rows[peak_row][1]);
  res.add("flexural_modulus", slope(xs, ys) * span * span * span / (48.0 * inom));
  res.add("bending_modulus_homogenised", e_bend);
  res.add("deflection_rate", v0);
  res.add("bond_failures", static_cast<double>(rig.failures()));
  res.add("steps", static_cast<double>(rig.stepIndex()));
  res.curves.push_back(std::move(curve));
  return res;
}

LabResult cantileverTest(const Config& c, const LabSettings& s) {
  const ModelParameters m0 = deriveModel(c);
  const int nz = s.layers > 0 ? s.layers : m0.layers;
  const int nx = s.length_sites, ny = 4;
  LabRig rig(c, nx, ny, nz);
  const ModelParameters& m = rig.model();
  const auto site = sites(rig);
  const std::vector<int> clamp = box(site, {0, -kAll, -kAll}, {1, kAll, kAll});
  const std::vector<int> col1 = box(site, {1, -kAll, -kAll}, {1, kAll, kAll});
  const std::vector<int> col2 = box(site, {2, -kAll, -kAll}, {2, kAll, kAll});
  const std::vector<int> tip = box(site, {nx - 1, -kAll, -kAll}, {nx - 1, kAll, kAll});
  rig.addGrip(clamp, kGripX | kGripY | kGripZ | kGripSpin);
  const double d = c.ice.diameter;
  // The built-in end lies between the last clamped and the first free column.
  const double face = 0.5 * (rig.meanPosition(col1, 0, true) + rig.meanPosition(col2, 0, true));
  const double length = rig.meanPosition(tip, 0, true) - face;
  const double b = ny * spacing(1, d), h = nz * spacing(2, d), area = b * h;
  const double inom = b * h * h * h / 12.0;
  const BarStiffness bar = barStiffness(m, 0, ny, nz, false);
  const BulkModuli bulk = bulkModuli(m);
  // A load along -z hogs the beam: its lower side is compressed.
  const double ei = bar.hogging[1], g = bulk.shear[1];
  const double omega1 =
      1.875104 * 1.875104 * std::sqrt(ei / (bulk.density * area)) / (length * length);
  const double period = 2.0 * M_PI / omega1;
  // Small: the root's bending stress 2 % of the bond strength.
  const double load = 0.02 * c.bond.tensile_strength * inom / (length * 0.5 * h);
  // A smooth ramp over 3 periods leaves a few % of the static deflection
  // oscillating at the first mode; the mean over its last period (after one
  // more at the full load) removes it.
  const double t_ramp = 3.0 * period / s.rate_scale, t_end = t_ramp + 2.0 * period;
  const double t_mean = t_end - period;
  const long every = std::max(1L, static_cast<long>(period / rig.dt() / 100.0));
  rig.setLoad(tip, {0.0, 0.0, 0.0});

  LabCurve curve;
  curve.name = "cantilever";
  curve.columns = {"time_s", "load_N", "tip_deflection_m"};
  double sum = 0.0;
  long count = 0;
  while (rig.time() < t_end && rig.stepIndex() < kMaxSteps) {
    const double p = load * smoothRamp(rig.time() + rig.dt(), t_ramp);
    rig.setLoadValue({0.0, 0.0, -p / static_cast<double>(tip.size())});
    rig.step();
    const double w = rig.meanPosition(tip, 2, true) - rig.meanPosition(tip, 2);
    if (rig.time() > t_mean) {
      sum += w;
      ++count;
    }
    if (rig.stepIndex() % every == 0) curve.rows.push_back({rig.time(), p, w});
  }
  const double w_eb = load * length * length * length / (3.0 * ei);
  const double w_t = w_eb + load * length / (5.0 / 6.0 * g * area);
  const double w = count > 0 ? sum / static_cast<double>(count) : 0.0;
  LabResult res = specimenResult("cantilever", rig);
  res.add("length", length);
  res.add("width", b);
  res.add("thickness", h);
  res.add("load", load);
  res.add("bending_stiffness", ei);
  res.add("bending_modulus_homogenised", ei / inom);
  res.add("shear_modulus_bulk", g);
  res.add("period", period);
  res.add("tip_deflection", w);
  res.add("tip_deflection_euler_bernoulli", w_eb);
  res.add("tip_deflection_timoshenko", w_t);
  res.add("deflection_ratio", w / w_t);
  res.add("bond_failures", static_cast<double>(rig.failures()));
  res.add("steps", static_cast<double>(rig.stepIndex()));
  res.curves.push_back(std::move(curve));
  return res;
}

namespace {

/// Speed of a velocity pulse between two sections: the distance over the
/// time between the peaks of their mean velocity (component `comp`).
struct PulseRun {
  double speed, theory;
  LabCurve curve;
};

PulseRun pulse(const Config& c, int nx, int ny, int nz, int comp, double theory_modulus,
               const char* name) {
  LabRig rig(c, nx, ny, nz);
  const auto site = sites(rig);
  const int mid_lo = ny / 4, mid_hi = ny - 1 - ny / 4;
  const std::vector<int> face = box(site, {0, -kAll, -kAll}, {0, kAll, kAll});
  const int x1 = nx / 4, x2 = (3 * nx) / 4;
  const std::vector<int> s1 = box(site, {x1, mid_lo, -kAll}, {x1, mid_hi, kAll});
  const std::vector<int> s2 = box(site, {x2, mid_lo, -kAll}, {x2, mid_hi, kAll});
  const int gf = rig.addGrip(face, kGripX | kGripY | kGripZ);
  const BulkModuli bulk = bulkModuli(rig.model());
  const double speed = std::sqrt(theory_modulus / bulk.density);
  const double d = c.ice.diameter;
  const double tau = 12.0 * d / speed;
  const double dist = rig.meanPosition(s2, 0, true) - rig.meanPosition(s1, 0, true);
  const double t_end = tau + 1.6 * (rig.meanPosition(s2, 0, true) + 4.0 * d) / speed;
  const double amp = 1e-3 * c.bond.tensile_strength / theory_modulus * speed;
  PulseRun out{};
  out.theory = speed;
  out.curve.name = name;
  out.curve.columns = {"time_s", "velocity_near_m_s", "velocity_far_m_s"};
  double best[2] = {-1.0, -1.0}, when[2] = {0.0, 0.0};
  const ParticleStore& h = rig.state();
  while (rig.time() < t_end && rig.stepIndex() < kMaxSteps) {
    const double t = rig.time() + 0.5 * rig.dt();
    const double sn = t < tau ? std::sin(M_PI * t / tau) : 0.0;
    Vec3 v{0.0, 0.0, 0.0};
    // A pull (tension: the lattice's open modulus), or a shear along +y.
    (comp == 0 ? v.x : v.y) = (comp == 0 ? -1.0 : 1.0) * amp * sn * sn;
    rig.setGripVelocity(gf, v);
    rig.step();
    double mean[2] = {0.0, 0.0};
    const std::vector<int>* sec[2] = {&s1, &s2};
    for (int k = 0; k < 2; ++k) {
      for (int i : *sec[k])
        mean[k] += comp == 0 ? h.vx[static_cast<size_t>(i)] : h.vy[static_cast<size_t>(i)];
      mean[k] /= static_cast<double>(sec[k]->size());
      if (mean[k] > best[k]) {
        best[k] = mean[k];
        when[k] = rig.time();
      }
    }
    out.curve.rows.push_back({rig.time(), mean[0], mean[1]});
  }
  out.speed = when[1] > when[0] ? dist / (when[1] - when[0]) : 0.0;
  return out;
}

}  // namespace

LabResult waveTest(const Config& c, const LabSettings& s) {
  const ModelParameters m0 = deriveModel(c);
  const int nz = s.layers > 0 ? s.layers : m0.layers;
  const BulkModuli bulk = bulkModuli(m0);
  // P: a slender bar (4 rows): the bar speed sqrt(E / rho) with its own E.
  const BarStiffness bar = barStiffness(m0, 0, 4, nz, false);
  PulseRun p = pulse(c, 48, 4, nz, 0, bar.youngs, "p_wave");
  // S: a wide plate, in-plane shear (SH0, non-dispersive): sqrt(G_xy / rho).
  PulseRun sh = pulse(c, 48, 48, nz, 1, bulk.shear[2], "s_wave");
  LabResult res;
  res.specimen = "waves";
  res.config_toml = toTomlString(specimenConfig(c, 48, 48, nz));
  res.add("element_diameter", c.ice.diameter);
  res.add("youngs_modulus_bar", bar.youngs);
  res.add("shear_modulus_bulk", bulk.shear[2]);
  res.add("density_lattice", bulk.density);
  res.add("p_wave_speed", p.speed);
  res.add("p_wave_speed_theory", p.theory);
  res.add("s_wave_speed", sh.speed);
  res.add("s_wave_speed_theory", sh.theory);
  res.curves.push_back(std::move(p.curve));
  res.curves.push_back(std::move(sh.curve));
  return res;
}

LabResult sizeTest(const Config& c, const LabSettings& s) {
  const double d0 = c.ice.diameter;
  const double scales[3] = {1.0, 0.75, 0.5};
  LabResult res;
  res.specimen = "size";
  res.config_toml = toTomlString(c);
  LabCurve curve;
  curve.name = "size";
  curve.columns = {"element_diameter_m", "tensile_strength_Pa", "compressive_strength_Pa",
                   "youngs_modulus_Pa", "particles"};
  for (int k = 0; k < 3; ++k) {
    Config ck = c;
    ck.ice.diameter = d0 * scales[k];
    ck.time.dt = 0.0;  // the stable step of each element size
    if (c.ice.layers > 0)
      ck.ice.layers = std::max(1, static_cast<int>(std::lround(c.ice.layers / scales[k])));
    LabSettings sk = s;
    sk.length_sites = static_cast<int>(std::lround(s.length_sites / scales[k]));
    sk.width_sites = static_cast<int>(std::lround(s.width_sites / scales[k]));
    sk.layers = 0;
    const LabResult t = uniaxialTest(ck, 0, false, sk);
    const LabResult q = uniaxialTest(ck, 0, true, sk);
    const std::string tag = "_" + std::to_string(k);
    res.add("element_diameter" + tag, ck.ice.diameter);
    res.add("tensile_strength" + tag, t.value("strength"));
    res.add("compressive_strength" + tag, q.value("strength"));
    res.add("youngs_modulus" + tag, t.value("youngs_modulus"));
    curve.rows.push_back({ck.ice.diameter, t.value("strength"), q.value("strength"),
                          t.value("youngs_modulus"), t.value("particles")});
  }
  res.curves.push_back(std::move(curve));
  return res;
}

}  // namespace icedem
