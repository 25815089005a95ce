// Checkpoint and restart of the DEM solver (DemSolver::save_state / load_state).
//
// What makes a restart bitwise: the particles are restored in the solver's own order (so every
// sum runs in the same order), the forces of the last step are restored (velocity Verlet's first
// half-kick uses them), and the neighbour lists are rebuilt from the positions they were built
// from, so they are the lists of the saved run, entry for entry. Contact histories are stored
// keyed by global particle ids (pairs) and by (id, wall index), so they do not depend on indices.
#include <unordered_map>
#include <unordered_set>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/integrator.hpp"
#include "framework/core/errors.hpp"

namespace vb::dem {

namespace {
constexpr const char* kVersion = "dem.format";
constexpr std::int64_t kFormat = 1;

std::vector<double> flat3(const std::vector<Eigen::Vector3d>& v, std::size_t lo, std::size_t hi) {
  std::vector<double> out;
  out.reserve(3 * (hi - lo));
  for (std::size_t i = lo; i < hi; ++i) out.insert(out.end(), {v[i].x(), v[i].y(), v[i].z()});
  return out;
}
}  // namespace

void DemSolver::save_state(StateArchive& a) const {
  if (!initialised_) throw RunError("DEM: save_state() before initialise()");
  // Over ranks every rank gathers the whole state, in the one order a single rank has
  // (dem_ranks.cpp), so the checkpoint is the same file whatever the rank count, and restarts on
  // any rank count.
  ParticleStore gathered;
  std::vector<Eigen::Vector3d> gathered_built;
  std::vector<PairHistory> gathered_pairs;
  std::vector<WallHistory> gathered_walls;
  if (distributed_) gather_state(gathered, gathered_built, gathered_pairs, gathered_walls);
  const ParticleStore& store = distributed_ ? gathered : store_;
  const std::vector<Eigen::Vector3d>& built_at = distributed_ ? gathered_built : list_.built_at;
  const std::size_t n = store.size();
  a.put_int(kVersion, kFormat);
  a.put_int("dem.n_free", std::int64_t(store.n_free));
  a.put_int("dem.steps", steps_);
  a.put_int("dem.rebuilds", rebuilds_);
  a.put_int("dem.sorts", sorts_);
  a.put_int("dem.rebuilds_since_sort", rebuilds_since_sort_);
  a.put_real("dem.t0", t0_);
  a.put_real("dem.t_built", t_built_);
  a.put_real("dem.skin", skin_);
  a.put_real("dem.dt", settings_.dt);
  a.put_int("dem.half_step_velocities", half_step_ ? 1 : 0);

  std::vector<std::int64_t> id(n), source(n), material(n);
  std::vector<double> pos(4 * n), vel(7 * n), ft(6 * n);
  for (std::size_t k = 0; k < n; ++k) {
    id[k] = std::int64_t(store.id[k]);
    source[k] = store.source[k];
    const PosRad& p = store.pos[k];
    const VelSpin& v = store.vel[k];
    const ForceTorque& f = store.ft[k];
    material[k] = v.material;
    std::copy_n(&p.x, 4, &pos[4 * k]);
    const double vv[7] = {v.vx, v.vy, v.vz, v.wx, v.wy, v.wz, store.mass[k]};
    std::copy_n(vv, 7, &vel[7 * k]);
    std::copy_n(&f.fx, 6, &ft[6 * k]);
  }
  a.put("dem.id", std::move(id));
  a.put("dem.source", std::move(source));
  // Each particle's cell at the last sort: its place in the order, for a restart over ranks.
  a.put("dem.sort_cell", std::vector<std::int64_t>(store.sort_cell.begin(), store.sort_cell.end()));
  a.put("dem.material", std::move(material));
  a.put("dem.position_radius", std::move(pos));
  a.put("dem.velocity_spin_mass", std::move(vel));
  a.put("dem.force_torque", std::move(ft));
  a.put("dem.external", flat3(store.external, 0, n));
  a.put("dem.reference", flat3(store.reference, 0, n));
  a.put("dem.built_at", flat3(built_at, 0, built_at.size()));

  std::vector<std::int64_t> pair_ids, wall_keys;
  std::vector<double> pair_xi, wall_xi;
  for (const PairHistory& h : (distributed_ ? gathered_pairs : list_.pair_histories())) {
    pair_ids.insert(pair_ids.end(), {std::int64_t(store.id[h.i]), std::int64_t(store.id[h.j])});
    pair_xi.insert(pair_xi.end(), {h.xi.x, h.xi.y, h.xi.z});
  }
  for (const WallHistory& h : (distributed_ ? gathered_walls : list_.wall_histories())) {
    wall_keys.insert(wall_keys.end(), {std::int64_t(store.id[h.particle]), std::int64_t(h.wall)});
    wall_xi.insert(wall_xi.end(), {h.xi.x, h.xi.y, h.xi.z});
  }
  a.put("dem.pair_history_ids", std::move(pair_ids));
  a.put("dem.pair_history", std::move(pair_xi));
  a.put("dem.wall_history_keys", std::move(wall_keys));
  a.put("dem.wall_history", std::move(wall_xi));
}

void DemSolver::load_state(const StateArchive& a) {
  if (a.integer(kVersion) != kFormat) throw RunError("DEM checkpoint: unknown format version");
  if (a.real("dem.dt") != settings_.dt)
    throw RunError("DEM checkpoint: saved with dt = " + std::to_string(a.real("dem.dt")) +
                   ", this solver has dt = " + std::to_string(settings_.dt));
  if (!prescribed_.law) prescribed_.law = std::make_shared<StationaryLaw>();
  const auto& id = a.ints("dem.id");
  const std::size_t n = id.size();
  const auto& source = a.ints("dem.source");
  const auto& material = a.ints("dem.material");
  const auto& pos = a.reals("dem.position_radius");
  const auto& vel = a.reals("dem.velocity_spin_mass");
  const auto& ft = a.reals("dem.force_torque");
  const auto& ext = a.reals("dem.external");
  const auto& ref = a.reals("dem.reference");
  const auto& built = a.reals("dem.built_at");
  const std::size_t n_free = std::size_t(a.integer("dem.n_free"));
  if (source.size() != n || material.size() != n || pos.size() != 4 * n || vel.size() != 7 * n ||
      ft.size() != 6 * n || ext.size() != 3 * n || ref.size() != 3 * n || n_free > n ||
      built.size() != 3 * n_free)
    throw RunError("DEM checkpoint: inconsistent array sizes");

  store_ = ParticleStore{};
  store_.resize(n);
  store_.n_free = n_free;
  for (std::size_t k = 0; k < n; ++k) {
    if (material[k] < 0 || std::size_t(material[k]) >= materials_.size())
      throw RunError("DEM checkpoint: particle with unknown material " + std::to_string(material[k]));
    store_.id[k] = std::uint64_t(id[k]);
    store_.source[k] = std::uint32_t(source[k]);
    store_.pos[k] = {pos[4 * k], pos[4 * k + 1], pos[4 * k + 2], pos[4 * k + 3]};
    const double* v = &vel[7 * k];
    store_.vel[k] = {v[0], v[1], v[2], v[3], v[4], v[5], k < n_free ? 1.0 / v[6] : 0.0, std::int32_t(material[k]), 0};
    store_.mass[k] = v[6];
    store_.ft[k] = {ft[6 * k], ft[6 * k + 1], ft[6 * k + 2], ft[6 * k + 3], ft[6 * k + 4], ft[6 * k + 5]};
    store_.inv_inertia[k] = 1.0 / (0.4 * v[6] * pos[4 * k + 3] * pos[4 * k + 3]);
    store_.external[k] = {ext[3 * k], ext[3 * k + 1], ext[3 * k + 2]};
    store_.has_external = store_.has_external || !store_.external[k].isZero(0.0);
    store_.reference[k] = {ref[3 * k], ref[3 * k + 1], ref[3 * k + 2]};
  }
  // Checkpoints from before the sort cells were saved: the saved order itself is the key.
  if (a.all_ints().count("dem.sort_cell") && a.ints("dem.sort_cell").size() == n) {
    const auto& sc = a.ints("dem.sort_cell");
    for (std::size_t k = 0; k < n; ++k) store_.sort_cell[k] = std::uint32_t(sc[k]);
  } else {
    for (std::size_t k = 0; k < n; ++k) store_.sort_cell[k] = std::uint32_t(k < n_free ? k : k - n_free);
  }
  skin_ = a.real("dem.skin");
  t0_ = a.real("dem.t0");
  steps_ = a.integer("dem.steps");
  const double t_built = a.real("dem.t_built");

  // Rebuild the lists exactly as they were built: from the positions of that moment, the walls
  // and prescribed particles where they stood then, and no sort.
  const std::int64_t steps_now = steps_;
  const double t0_now = t0_;
  const std::vector<PosRad> now_pos(store_.pos.begin(), store_.pos.end());
  const std::vector<VelSpin> now_vel(store_.vel.begin(), store_.vel.end());
  for (std::size_t k = 0; k < n_free; ++k)
    store_.pos[k].x = built[3 * k], store_.pos[k].y = built[3 * k + 1], store_.pos[k].z = built[3 * k + 2];
  set_prescribed(store_, prescribed_.law->at(t_built).displacement, 0.0, prescribed_.axis, 1);
  finish_setup();
  total_particles_ = n;
  owned_free_ = n_free;
  // Over ranks: this rank's slab of the particles where they stood at the build (ghosts too), so
  // the lists built below are the saved run's for every particle this rank owns.
  if (distributed_) keep_own_slab();
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(t_built);
  {
    const auto scan = list_.scan;  // the CPU's candidate scan, chosen at construction
    list_ = NeighbourList{};
    list_.scan = scan;
  }
  // rebuild() stamps t_built_ = time(); make time() read t_built for the moment.
  t0_ = t_built;
  steps_ = 0;
  rebuild(false);
  t0_ = t0_now;
  steps_ = steps_now;
  if (distributed_) {
    // The store was filtered and reordered: the current states by id.
    std::unordered_map<std::uint64_t, std::uint32_t> saved;
    saved.reserve(n);
    for (std::size_t k = 0; k < n; ++k) saved.emplace(std::uint64_t(id[k]), std::uint32_t(k));
    for (std::size_t k = 0; k < store_.size(); ++k) {
      const std::uint32_t q = saved.at(store_.id[k]);
      store_.pos[k] = now_pos[q], store_.vel[k] = now_vel[q];
    }
  } else {
    std::copy(now_pos.begin(), now_pos.end(), store_.pos.begin());
    std::copy(now_vel.begin(), now_vel.end(), store_.vel.begin());
  }
  t_built_ = t_built;
  steps_built_ = std::llround((t_built - t0_) / settings_.dt);  // the step of the build (time() = t0 + steps dt)
  // The centre the next step measures from, as the last step before the save left it.
  DisplacementBox box = displacement_box(store_, list_.built_at, Eigen::Vector3d::Zero());
  if (distributed_) reduce_box(box);
  reach_centre_ = box_centre(box);
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_now_[w] = walls_[w].state(time(), time() - 0.5 * settings_.dt);

  std::unordered_map<std::uint64_t, std::uint32_t> index;
  index.reserve(store_.size());
  for (std::size_t k = 0; k < store_.size(); ++k) index.emplace(store_.id[k], std::uint32_t(k));
  std::unordered_set<std::uint64_t> all_ids;  // over ranks: ids held by other ranks are skipped
  if (distributed_)
    for (std::size_t k = 0; k < n; ++k) all_ids.insert(std::uint64_t(id[k]));
  constexpr std::uint32_t kElsewhere = 0xffffffffu;
  auto lookup = [&](std::int64_t gid) {
    auto it = index.find(std::uint64_t(gid));
    if (it != index.end()) return it->second;
    if (distributed_ && all_ids.count(std::uint64_t(gid))) return kElsewhere;
    throw RunError("DEM checkpoint: history names unknown particle id " + std::to_string(gid));
  };
  const auto& pid = a.ints("dem.pair_history_ids");
  const auto& pxi = a.reals("dem.pair_history");
  const auto& wkey = a.ints("dem.wall_history_keys");
  const auto& wxi = a.reals("dem.wall_history");
  if (pid.size() % 2 || pxi.size() != 3 * (pid.size() / 2) || wkey.size() % 2 || wxi.size() != 3 * (wkey.size() / 2))
    throw RunError("DEM checkpoint: inconsistent contact history");
  std::vector<PairHistory> pairs;
  std::vector<WallHistory> walls;
  for (std::size_t r = 0; r < pid.size() / 2; ++r) {
    const std::uint32_t i = lookup(pid[2 * r]), j = lookup(pid[2 * r + 1]);
    if (i != kElsewhere && j != kElsewhere) pairs.push_back({i, j, Vec3{pxi[3 * r], pxi[3 * r + 1], pxi[3 * r + 2]}});
  }
  for (std::size_t r = 0; r < wkey.size() / 2; ++r)
    if (const std::uint32_t i = lookup(wkey[2 * r]); i != kElsewhere)
      walls.push_back({i, std::uint16_t(wkey[2 * r + 1]), Vec3{wxi[3 * r], wxi[3 * r + 1], wxi[3 * r + 2]}});
  list_.restore(std::move(pairs), std::move(walls));

  half_step_ = a.integer("dem.half_step_velocities") != 0;
  rebuilds_ = a.integer("dem.rebuilds");
  sorts_ = a.integer("dem.sorts");
  rebuilds_since_sort_ = a.integer("dem.rebuilds_since_sort");
  relaxing_ = settings_.relax_time > 0.0 && time() < settings_.relax_time;
  initialised_ = true;
}

}  // namespace vb::dem
