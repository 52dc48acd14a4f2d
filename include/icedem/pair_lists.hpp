#pragma once
/// \file pair_lists.hpp
/// The CPU backend's lists of the pairs one rank evaluates, each pair once
/// (kernels/pair_forces.hpp), and the scratch their results go to. Built
/// with the neighbour lists; valid until the next build.
#include <cstdint>
#include <memory>
#include <vector>

#include "icedem/kernels/pair_records.hpp"
#include "icedem/particle_view.hpp"

namespace icedem {

/// An uninitialised array of trivial T: pages never written are never
/// touched. A copy gets its own array of the same size, contents undefined
/// (scratch that each step writes before reading).
template <class T>
class ScratchArray {
 public:
  ScratchArray() = default;
  ScratchArray(const ScratchArray& o) { reserve(o.m_size); }
  ScratchArray& operator=(const ScratchArray& o) {
    if (this != &o) reserve(o.m_size);
    return *this;
  }
  // Moved, the contents go along (ContactRecordBuffers keeps the last
  // step's records through a move; a copy has room only).
  ScratchArray(ScratchArray&& o) noexcept : m_data(std::move(o.m_data)), m_size(o.m_size) {
    o.m_size = 0;
  }
  ScratchArray& operator=(ScratchArray&& o) noexcept {
    m_data = std::move(o.m_data);
    m_size = o.m_size;
    o.m_size = 0;
    return *this;
  }
  void reserve(size_t n) {
    if (n <= m_size) return;
    m_data.reset(new T[n]);
    m_size = n;
  }
  T* data() { return m_data.get(); }

 private:
  std::unique_ptr<T[]> m_data;
  size_t m_size = 0;
};

/// Two record buffers, this step's and the last step's, swapped by flip().
/// A copy (of a ParticleSystem) has room but no records: its first step
/// reads the histories from the slots (previous() is null), as the first
/// step after a build does.
struct ContactRecordBuffers {
  ScratchArray<ContactRecord> buffer[2];
  int current = 0;
  bool current_written = false;  ///< a step has begun since the build or copy
  bool previous_valid = false;   ///< the other buffer holds the last step's records
  ContactRecordBuffers() = default;
  ContactRecordBuffers(const ContactRecordBuffers& o) : buffer{o.buffer[0], o.buffer[1]} {}
  ContactRecordBuffers& operator=(const ContactRecordBuffers& o) {
    if (this != &o) *this = ContactRecordBuffers(o);
    return *this;
  }
  ContactRecordBuffers& operator=(ContactRecordBuffers&&) = default;
  ContactRecordBuffers(ContactRecordBuffers&&) = default;
  void reserve(size_t n) {
    buffer[0].reserve(n);
    buffer[1].reserve(n);
    current_written = previous_valid = false;
  }
  void flip() {
    previous_valid = current_written;
    current ^= 1;
    current_written = true;
  }
  ContactRecord* now() { return buffer[current].data(); }
  const ContactRecord* previous() { return previous_valid ? buffer[current ^ 1].data() : nullptr; }
};

class PairLists {
 public:
  /// From the bond partners and neighbour lists of the last build, and the
  /// force part of each owned particle (halo[i] = 1: reads a ghost). A pair
  /// is evaluated by its end of lowest (part, local index), ghosts last: a
  /// pair lies in the part of its evaluating end, and an Interior
  /// particle's pairs are all in the Interior part. The lists are grouped
  /// by evaluating end, in (part, index) order: its position in the fused
  /// sweep (FusedSchedule).
  void build(const ParticleView& v, const int32_t* halo);

  /// Pairs of part 0 (Interior) then part 1 (Halo): [begin(0), begin(1)),
  /// [begin(1), begin(2)).
  int bondBegin(int part) const { return m_bond_begin[part]; }
  int contactBegin(int part) const { return m_contact_begin[part]; }
  /// Evaluator positions of part 0 then part 1 (the fused sweep's,
  /// FusedSchedule): [positionBegin(part), positionBegin(part + 1)).
  int positionBegin(int part) const { return m_position_begin[part]; }
  FusedSchedule schedule() const;

  /// Starts a step (before the first pair pass): this step's records go to
  /// the other buffer, the last step's stay readable (PairView::prev_records).
  void beginStep() {
    m_record_count = 0;
    m_records.flip();
  }
  PairView view();

  /// Whether the lists were built for this many owned and total particles.
  bool builtFor(int n_owned, int n_total) const {
    return m_built && m_owned == n_owned && m_total == n_total;
  }
  void invalidate() { m_built = false; }

  /// Bytes per owned particle of this scratch in a bonded sheet (for the
  /// memory estimate): bond-slot records, neighbour ends, pair lists and
  /// contact records for every listed pair touching.
  static double bytesPerParticle();

 private:
  bool m_built = false;
  int m_owned = 0, m_total = 0;
  std::vector<BondPair> m_bond_pairs;
  std::vector<ContactPair> m_contact_pairs;
  std::vector<BondEnd> m_bond_end;
  std::vector<int8_t> m_bond_fail;
  std::vector<int32_t> m_nbr_end;
  std::vector<int32_t> m_contact_rec;
  std::vector<int8_t> m_contact_hint;
  // The fused sweep's schedule (FusedSchedule), per evaluator position.
  std::vector<int32_t> m_order, m_bond_at, m_contact_at, m_lo;
  void buildLowestPositions();
  // Only the records of touching pairs are written: the pages of the
  // unused rest are never touched.
  ContactRecordBuffers m_records;
  int32_t m_record_count = 0;
  int m_bond_begin[3] = {0, 0, 0}, m_contact_begin[3] = {0, 0, 0};
  int m_position_begin[3] = {0, 0, 0};
};

}  // namespace icedem
