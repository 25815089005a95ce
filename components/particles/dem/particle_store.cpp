#include "components/particles/dem/particle_store.hpp"

namespace vb::dem {

void ParticleStore::resize(std::size_t n) {
  pos.resize(n);
  vel.resize(n);
  ft.resize(n);
  mass.resize(n);
  inv_inertia.resize(n);
  external.resize(n, Eigen::Vector3d::Zero());
  reference.resize(n, Eigen::Vector3d::Zero());
  id.resize(n);
  source.resize(n);
  sort_cell.resize(n, 0);
  if (!ghost.empty()) ghost.resize(n, 0);
}

namespace {
template <class T> void apply(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.empty()) return;  // an optional array (ghost)
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  apply(pos, order);
  apply(vel, order);
  apply(ft, order);
  apply(mass, order);
  apply(inv_inertia, order);
  apply(external, order);
  apply(reference, order);
  apply(id, order);
  apply(source, order);
  apply(sort_cell, order);
  apply(ghost, order);
}

}  // namespace vb::dem
