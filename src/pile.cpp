#include "icedem/pile.hpp"

#include <stdexcept>
#include <string>

namespace icedem {

Pile::Pile(const ModelParameters& m, double axis_x, double axis_y) : m_s{} {
  m_s.fixed = m.pile_fixed ? 1 : 0;
  m_s.x0 = axis_x;
  m_s.y0 = axis_y;
  m_s.radius = m.pile_radius;
  m_s.dof[0] = m.pile_x;
  m_s.dof[1] = m.pile_y;
  m_s.dof[2] = m.pile_rot;
}

std::vector<double> Pile::pack() const {
  std::vector<double> v;
  v.reserve(kPackedWords);
  for (int d = 0; d < 3; ++d) {
    v.push_back(m_s.state[d].q);
    v.push_back(m_s.state[d].v);
    v.push_back(m_s.full[d].q);
    v.push_back(m_s.full[d].v);
  }
  v.push_back(m_s.load.fx);
  v.push_back(m_s.load.fy);
  v.push_back(m_s.load.mz);
  return v;
}

void Pile::unpack(const std::vector<double>& v) {
  if (v.size() != static_cast<size_t>(kPackedWords))
    throw std::runtime_error("pile state: expected " + std::to_string(kPackedWords) + " values");
  size_t k = 0;
  for (int d = 0; d < 3; ++d) {
    m_s.state[d].q = v[k++];
    m_s.state[d].v = v[k++];
    m_s.full[d].q = v[k++];
    m_s.full[d].v = v[k++];
  }
  m_s.load.fx = v[k++];
  m_s.load.fy = v[k++];
  m_s.load.mz = v[k++];
}

}  // namespace icedem
