#include "checksum.hpp"

#include <cstring>

namespace icedem {
namespace checksum {

namespace {
uint64_t mix(uint64_t z) {
  z ^= z >> 30;
  z *= 0xbf58476d1ce4e5b9ULL;
  z ^= z >> 27;
  z *= 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

uint64_t row(int64_t gid, const void* bytes, size_t len) {
  static_assert(sizeof(uint64_t) == 8, "64-bit words");
  const unsigned char* p = static_cast<const unsigned char*>(bytes);
  uint64_t h = mix(static_cast<uint64_t>(gid) + 0x9e3779b97f4a7c15ULL);
  size_t k = 0;
  for (; k + 8 <= len; k += 8) {
    uint64_t w;
    std::memcpy(&w, p + k, 8);  // little-endian hosts: the file's byte order
    h = mix(h ^ w);
  }
  if (k < len) {
    uint64_t w = 0;
    std::memcpy(&w, p + k, len - k);
    h = mix(h ^ w);
  }
  return mix(h ^ static_cast<uint64_t>(len));
}

std::vector<uint64_t> sumAll(const std::vector<uint64_t>& local, const Communicator& comm) {
  std::vector<int64_t> halves(2 * local.size());
  for (size_t k = 0; k < local.size(); ++k) {
    halves[2 * k] = static_cast<int64_t>(local[k] >> 32);
    halves[2 * k + 1] = static_cast<int64_t>(local[k] & 0xffffffffULL);
  }
  comm.sumAll(halves);
  std::vector<uint64_t> out(local.size());
  for (size_t k = 0; k < local.size(); ++k)
    out[k] =
        (static_cast<uint64_t>(halves[2 * k]) << 32) + static_cast<uint64_t>(halves[2 * k + 1]);
  return out;
}

}  // namespace checksum
}  // namespace icedem
