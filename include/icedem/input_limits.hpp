#pragma once
/// \file input_limits.hpp
/// Checks of a case beyond the range of each key (config.cpp) and the laws'
/// own checks (model_parameters.cpp): what cannot be counted, stored or
/// allocated, and what would run but mean nothing. Each refusal is a
/// ConfigError (one line naming the key, the value and the fix, exit code 2)
/// raised before anything is allocated or written.
#include <cstdint>
#include <string>
#include <vector>

#include "icedem/config.hpp"
#include "icedem/model_parameters.hpp"

namespace icedem {

/// A case path must name a regular, non-empty file: a directory, a device
/// (/dev/null) or an empty file is "not a case file".
void checkCaseFile(const std::string& path);

/// The lattice dimensions HcpLattice will have, in doubles (no overflow for
/// absurd sizes): columns, rows, layers and elements; and what a run holds
/// at most: `peak` elements at once (the sheet's count; with ice.feed a
/// domain full of intact ice down to the clearing line, more than clearing
/// ever leaves), and `gids` global ids handed out by t_end (with feed the
/// sheet's plus a column per spacing D the rows advance: every rank's gid
/// map spans them).
struct SheetSize {
  double nx = 0, ny = 0, nz = 0, count = 0;
  double peak = 0, gids = 0;
};
SheetSize sheetSize(const Config& c);

/// Refuses a case that cannot be represented or run meaningfully: texts too
/// long for an HDF5 attribute, a lattice whose indices overflow, a step
/// count beyond what a double counts exactly, a sheet thinner than half a
/// layer, a pile beside the sheet, an ice speed that crosses more than a
/// twentieth of an element per step.
void checkInputLimits(const Config& c, const ModelParameters& m);

/// Lines starting "warning: " for what runs but may not be what was meant
/// (a sheet shorter than the run needs, thinner than one element, a pile
/// partly beside the sheet).
std::vector<std::string> inputWarnings(const Config& c, const ModelParameters& m);

/// Bytes of state and work arrays per owned particle.
double bytesPerParticle();
/// Estimated memory of one rank [bytes] for `count` elements at once on
/// `ranks` ranks: its share of the particles (with a ghost allowance) and
/// the dense gid map of `gids` ids (default: count) that every rank holds.
double estimatedBytesPerRank(double count, int ranks, double gids = -1.0);
/// Memory this rank may use [bytes]: MemAvailable of /proc/meminfo (and the
/// cgroup limit, if lower) shared by the `local_ranks` ranks of the node;
/// negative when it cannot be told.
double availableBytesPerRank(int local_ranks);
/// Refuses (ConfigError) a sheet whose estimate exceeds `available` bytes
/// per rank (negative: unknown, no check). Every rank must pass the same
/// `available` (the smallest over the ranks) so all decide alike.
void checkMemory(const Config& c, int ranks, double available);

}  // namespace icedem
