#pragma once
/// \file scoped_timer.hpp
/// Adds the wall time of a scope to a counter [s]: one per phase of the step
/// (Simulation::step), so the phases read as code and the split of the run's
/// time (StepTimers) follows them. A null counter times nothing.
#include <chrono>

namespace icedem {

class ScopedTimer {
 public:
  explicit ScopedTimer(double* into) : m_into(into) {
    if (m_into) m_t0 = std::chrono::steady_clock::now();
  }
  explicit ScopedTimer(double& into) : ScopedTimer(&into) {}
  ~ScopedTimer() {
    if (m_into)
      *m_into += std::chrono::duration<double>(std::chrono::steady_clock::now() - m_t0).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* m_into;
  std::chrono::steady_clock::time_point m_t0{};
};

}  // namespace icedem
