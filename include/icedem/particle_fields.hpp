#pragma once
/// \file particle_fields.hpp
/// The one list of per-particle arrays (Cabana's member types): every place
/// that must touch all of a particle's arrays (storage, views, device
/// mirrors, compaction, migration records, checkpoints) expands these lists,
/// so a new field is added here and nowhere else.
#include <cstdint>

#include "icedem/physics/bond_state.hpp"

namespace icedem {

/// Bond slots per particle: the HCP coordination number.
constexpr int kMaxBonds = 12;
/// Contact shear-history slots per particle (12 touching equal spheres at
/// most without overlap; 4 more for compressed crushing zones).
constexpr int kMaxContacts = 16;
/// Neighbour-list capacity per particle within the cutoff 2r + skin.
constexpr int kMaxNeighbors = 32;

/// Rows of an array: owned + ghosts, or owned particles only.
constexpr bool kRowsAll = false;
constexpr bool kRowsOwned = true;

/// Particle flag bits.
enum ParticleFlag : int32_t {
  kFlagBoundary = 1,  ///< far-field boundary element (physics.md §7)
};

}  // namespace icedem

// clang-format off
/// Per-particle doubles that belong to the state: positions, velocities,
/// angular velocities, the last force and torque (velocity Verlet needs them
/// for the first half kick), the reference lattice position, the pile-contact
/// shear displacement.
#define ICEDEM_PARTICLE_REALS(X) \
  X(x) X(y) X(z) X(vx) X(vy) X(vz) X(wx) X(wy) X(wz) X(fx) X(fy) X(fz) X(tx) X(ty) X(tz) \
  X(x0) X(y0) X(z0) X(pds_x) X(pds_y) X(pds_z)

/// Per-bond-slot doubles (BondState), slot s of particle i at bondSlot(p, i, s).
#define ICEDEM_BOND_REALS(X) \
  X(us_x) X(us_y) X(us_z) X(tn) X(ts_x) X(ts_y) X(ts_z) X(damage) X(dmax) X(d0) X(t0) X(gc)

/// Per-contact-slot doubles: the stored tangential displacement, slot c of
/// particle i at contactSlot(p, i, c).
#define ICEDEM_CONTACT_REALS(X) X(cs_x) X(cs_y) X(cs_z)

/// What a ghost needs: what a pair evaluation reads of the partner.
#define ICEDEM_GHOST_REALS(X) X(x) X(y) X(z) X(vx) X(vy) X(vz) X(wx) X(wy) X(wz)

/// Every array, as ICEDEM_ARRAY(name, type, empty value, slots per particle,
/// rows): the consumer defines ICEDEM_ARRAY, expands ICEDEM_STATE_ARRAYS
/// and/or ICEDEM_WORK_ARRAYS, and undefines it.
///
/// State: migrates with the particle and goes into checkpoints, in this
/// order (the checkpoint's dataset order and migration record layout).
///   gid              global id (-1: none)
///   flags            ParticleFlag bits
///   bond_partner     partner gid per bond slot, -1 empty
///   bond_status      BondStatus per slot
///   contact_partner  partner gid per contact slot, -1 empty
#define ICEDEM_STATE_ARRAYS \
  ICEDEM_PARTICLE_REALS(ICEDEM_REAL_ALL_) \
  ICEDEM_ARRAY(gid, int64_t, -1, 1, kRowsAll) \
  ICEDEM_ARRAY(flags, int32_t, 0, 1, kRowsAll) \
  ICEDEM_BOND_REALS(ICEDEM_REAL_BOND_) \
  ICEDEM_ARRAY(bond_partner, int64_t, -1, kMaxBonds, kRowsOwned) \
  ICEDEM_ARRAY(bond_status, int32_t, kBondEmpty, kMaxBonds, kRowsOwned) \
  ICEDEM_CONTACT_REALS(ICEDEM_REAL_CONTACT_) \
  ICEDEM_ARRAY(contact_partner, int64_t, -1, kMaxContacts, kRowsOwned)

/// Work arrays: derived at a rebuild or written every step, owned rows only;
/// not migrated, not checkpointed (compaction keeps them in step).
///   bond_local     partner's local index per bond slot, -1 when absent
///   bond_pair      per bond slot, what the GPU's bond loop needs of the pair
///                  (kernels/bond_copies.hpp): the partner's slot of this bond,
///                  or kBondPairOwnCopy, and kBondPairLower when this particle
///                  has the lower gid
///   nbr            neighbour local indices (neighborSlot), sorted by gid
///   nbr_count      neighbours per owned particle
///   pile_fx/fy/mz  this step's force [N] and moment about the axis [N m] on the pile
///   pile_touch     1 when touching the pile
///   failures       bonds failed this step, counted once (lower gid), packed by cause (tallyFailure)
///   overflow       contacts without a free history slot this step
///   missing        intact bonds whose partner is not on this rank (must stay 0)
///   contact_force  sum of contact normal force magnitudes [N] (snapshots)
///   xr/yr/zr       position at the last neighbour-list build [m]
///   slack2         squared rebuild allowance beyond half the skin (RebuildAllowance; 0 for
///                  most): DisplacementSq subtracts it [m^2]
#define ICEDEM_WORK_ARRAYS \
  ICEDEM_ARRAY(bond_local, int32_t, -1, kMaxBonds, kRowsOwned) \
  ICEDEM_ARRAY(bond_pair, int8_t, 15, kMaxBonds, kRowsOwned) \
  ICEDEM_ARRAY(nbr, int32_t, -1, kMaxNeighbors, kRowsOwned) \
  ICEDEM_ARRAY(nbr_count, int32_t, 0, 1, kRowsOwned) \
  ICEDEM_ARRAY(pile_fx, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(pile_fy, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(pile_mz, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(pile_touch, int32_t, 0, 1, kRowsOwned) \
  ICEDEM_ARRAY(failures, int32_t, 0, 1, kRowsOwned) \
  ICEDEM_ARRAY(overflow, int32_t, 0, 1, kRowsOwned) \
  ICEDEM_ARRAY(missing, int32_t, 0, 1, kRowsOwned) \
  ICEDEM_ARRAY(contact_force, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(xr, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(yr, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(zr, double, 0.0, 1, kRowsOwned) \
  ICEDEM_ARRAY(slack2, double, 0.0, 1, kRowsOwned)

#define ICEDEM_ALL_ARRAYS ICEDEM_STATE_ARRAYS ICEDEM_WORK_ARRAYS

// The name lists above seen as arrays.
#define ICEDEM_REAL_ALL_(name) ICEDEM_ARRAY(name, double, 0.0, 1, kRowsAll)
#define ICEDEM_REAL_BOND_(name) ICEDEM_ARRAY(name, double, 0.0, kMaxBonds, kRowsOwned)
#define ICEDEM_REAL_CONTACT_(name) ICEDEM_ARRAY(name, double, 0.0, kMaxContacts, kRowsOwned)
// clang-format on
