#pragma once
/// \file history_writer.hpp
/// The load and vibration history (docs/output-format.md): one row per
/// sample, appended to extendible datasets; written by rank 0 only, flushed
/// regularly so a killed run keeps what it had computed.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace icedem {

/// One row of /history.
struct HistorySample {
  double time = 0, force_x = 0, force_y = 0, moment_z = 0;
  double pile_x = 0, pile_y = 0, pile_rotation = 0, pile_vx = 0, pile_vy = 0, pile_omega = 0;
  double ice_speed = 0, relative_velocity = 0;
  int64_t bond_failures = 0, bond_failures_total = 0, pile_contacts = 0;
  int64_t bond_failures_shear_total = 0, bond_failures_instant_total = 0;
};

/// Root attributes of the history file.
struct HistoryAttributes {
  std::string version, config, case_name, failure_model;
  int64_t rank_count = 1, pile_fixed = 1, particles = 0, bonds = 0;
  double time_step = 0, sample_interval = 0, ice_speed = 0, ice_thickness = 0;
  double ice_compressive_strength = 0, pile_diameter = 0, pile_mass = 0, pile_stiffness = 0;
  double pile_damping_ratio = 0, pile_natural_frequency_hz = 0;
  double ice_lattice_thickness = 0, ice_mass_thickness = 0;  ///< the sheet's (physics.md 1)
};

/// The configuration (resolved TOML) stored in the history file at `path`;
/// empty when the file has none or cannot be read.
std::string storedHistoryConfig(const std::string& path);

class HistoryWriter {
 public:
  /// Creates `path` (truncating), or with `resume_time` >= 0 opens it and
  /// drops the rows after resume_time (a restart continues without
  /// duplicated or missing samples).
  HistoryWriter(const std::string& path, const HistoryAttributes& attrs, double resume_time = -1.0);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;

  void append(const HistorySample& s);
  /// Writes buffered rows and flushes the file.
  void flush();
  int64_t rows() const { return m_rows + static_cast<int64_t>(m_buffer.size()); }

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  std::vector<HistorySample> m_buffer;
  int64_t m_rows = 0;
};

}  // namespace icedem
