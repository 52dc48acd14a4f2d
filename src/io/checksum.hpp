#pragma once
// Private to src/io: the checksums of checkpoint datasets
// (docs/output-format.md). A row's hash mixes its gid with its bytes; a
// dataset's checksum is the sum of its rows' hashes mod 2^64, which does not
// depend on how the rows are split over ranks or in what order they come.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "icedem/comm/communicator.hpp"

namespace icedem {
namespace checksum {

/// Hash of one row: splitmix64's finaliser chained over the row's bytes as
/// little-endian 64-bit words (the last one zero-padded), seeded with the
/// gid and closed with the length.
uint64_t row(int64_t gid, const void* bytes, size_t len);

/// Sums over ranks, exactly: each value travels as two 32-bit halves in
/// int64 sums (no overflow below 2^31 ranks), recombined mod 2^64.
std::vector<uint64_t> sumAll(const std::vector<uint64_t>& local, const Communicator& comm);

}  // namespace checksum
}  // namespace icedem
