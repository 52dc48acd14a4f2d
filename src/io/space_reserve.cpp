#include "space_reserve.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace icedem {

SpaceReserve::SpaceReserve(std::string path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  const bool ok = ::posix_fallocate(fd, 0, static_cast<off_t>(kBytes)) == 0;
  ::close(fd);
  if (!ok) {
    std::remove(path.c_str());
    return;
  }
  m_path = std::move(path);
}

void SpaceReserve::release() {
  if (m_path.empty()) return;
  std::remove(m_path.c_str());
  m_path.clear();
}

}  // namespace icedem
