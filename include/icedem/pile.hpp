#pragma once
/// \file pile.hpp
/// The pile: a rigid cylinder on a 3-DOF oscillator (x, y, rotation z),
/// physics.md §8. Its state and step are pile_motion.hpp's; this is the
/// host's copy with the checkpoint layout. A fixed pile never moves.
#include <vector>

#include "icedem/model_parameters.hpp"
#include "icedem/physics/pile_motion.hpp"

namespace icedem {

class Pile {
 public:
  /// Words of pack(): q and v of `state` and of `full` per degree of
  /// freedom, then the load (fx, fy, mz); the checkpoint's pile_state.
  static constexpr int kPackedWords = 15;

  Pile() : m_s{} { m_s.fixed = 1; }
  Pile(const ModelParameters& m, double axis_x, double axis_y);

  /// Second half kick of the step that produced `load`; afterwards the state
  /// is the full-step state (what the history records).
  void finishStep(const PileLoad& load, double dt) { pileFinishStep(m_s, load, dt); }
  /// First half kick and drift of the next step with the same load.
  void beginStep(double dt) { pileBeginStep(m_s, dt); }

  /// For contact: position and velocity at the next force evaluation.
  PileKinematics kinematics() const { return pileKinematics(m_s); }
  /// Full-step state recorded at the last finishStep.
  DofState x() const { return m_s.full[0]; }
  DofState y() const { return m_s.full[1]; }
  DofState rotation() const { return m_s.full[2]; }
  const PileLoad& load() const { return m_s.load; }
  bool fixed() const { return m_s.fixed != 0; }
  double axisX() const { return m_s.x0; }
  double axisY() const { return m_s.y0; }

  /// The whole state, as the backend's pile update takes and returns it.
  const PileState& state() const { return m_s; }
  void setState(const PileState& s) { m_s = s; }

  /// For checkpoints (kPackedWords values).
  std::vector<double> pack() const;
  void unpack(const std::vector<double>& v);

 private:
  PileState m_s;
};

}  // namespace icedem
