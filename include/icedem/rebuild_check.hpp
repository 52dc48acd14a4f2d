#pragma once
/// \file rebuild_check.hpp
/// What a rebuild check reads of the particles (the backend's maxima over
/// its owned particles) and what the ranks agree on (the maxima over every
/// rank): whether a rebuild is due now, and the room, speed and acceleration
/// that bound how many steps the next check may wait (Simulation::checkInterval).

namespace icedem {

struct RebuildCheck {
  double excess2 = 0;  ///< max |x - x_build|^2 - slack2: a rebuild is due above (skin/2)^2
  double overrun = 0;  ///< max AllowanceOverrun: minus the room left before a rebuild [m]
  double speed2 = 0;   ///< max squared speed (+inf for a non-finite one)
  double force2 = 0;   ///< max squared force of the last evaluation [N^2] (+inf non-finite)
};

}  // namespace icedem
