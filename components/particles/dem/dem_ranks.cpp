// The DEM over ranks (issue 13): slabs along x (decomposition.hpp), ghosts, migration.
//
// Why the particles come out bitwise the same on any rank count (with one thread per rank):
//   - every rank orders its particles by (sort_cell, id), a restriction of the one order a single
//     rank has (spatial_sort.hpp), and a rank holds, for each particle it owns, every particle
//     within a cutoff of it (ghosts within 2 r_max + skin of its slab at the build);
//   - so an owned particle's neighbour row, and the rows before it that hold it, are the
//     single-rank ones, entry for entry, and its force is summed in the same order (a row's sum
//     is carried across batches, pair_batch.hpp);
//   - every decision that changes the lists (rebuild, skin, sort) is taken from global values
//     reduced exactly (minima, maxima, integer sums), so all ranks rebuild at the same steps;
//   - ghost-owned pairs are computed on both ranks from identical states, so both keep the same
//     tangential history; each rank applies forces only to the particles it owns.
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/diagnostics.hpp"
#include "components/particles/dem/integrator.hpp"
#include "framework/core/errors.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb::dem {

namespace {

// Everything a particle takes to another rank.
struct ParticleRecord {
  PosRad pos;
  VelSpin vel;
  ForceTorque ft;
  double mass, inv_inertia;
  double external[3], reference[3];
  std::uint64_t id;
  std::uint32_t source, sort_cell;
};

// All-to-all of per-destination lists of trivially copyable records; the result is the
// concatenation in source-rank order, with each entry's source rank in `from` if given.
template <class T>
std::vector<T> exchange_all(const std::vector<std::vector<T>>& send, std::vector<int>* from = nullptr) {
  const int P = int(send.size());
  std::vector<int> sc(P), rc(P), sd(P, 0), rd(P, 0);
  for (int r = 0; r < P; ++r) sc[r] = int(send[r].size() * sizeof(T));
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, parallel::comm());
  std::size_t st = 0, rt = 0;
  for (int r = 0; r < P; ++r) sd[r] = int(st), st += std::size_t(sc[r]), rd[r] = int(rt), rt += std::size_t(rc[r]);
  std::vector<char> sbuf(st), rbuf(rt);
  for (int r = 0; r < P; ++r)
    if (!send[r].empty()) std::memcpy(sbuf.data() + sd[r], send[r].data(), std::size_t(sc[r]));
  MPI_Alltoallv(sbuf.data(), sc.data(), sd.data(), MPI_BYTE, rbuf.data(), rc.data(), rd.data(), MPI_BYTE,
                parallel::comm());
  std::vector<T> out(rt / sizeof(T));
  if (rt) std::memcpy(static_cast<void*>(out.data()), rbuf.data(), rt);
  if (from) {
    from->clear();
    for (int r = 0; r < P; ++r) from->insert(from->end(), std::size_t(rc[r]) / sizeof(T), r);
  }
  return out;
}

// Every rank's list, concatenated in rank order, on every rank; with each entry's rank in
// `from` if given.
template <class T>
std::vector<T> gather_all(const std::vector<T>& mine, std::vector<int>* from = nullptr) {
  const int P = parallel::size();
  std::vector<int> counts(static_cast<std::size_t>(P)), offsets(static_cast<std::size_t>(P), 0);
  const int bytes = int(mine.size() * sizeof(T));
  MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, parallel::comm());
  int total = 0;
  for (int r = 0; r < P; ++r) offsets[std::size_t(r)] = total, total += counts[std::size_t(r)];
  std::vector<char> buf(std::size_t(total) + 1);
  MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, buf.data(), counts.data(), offsets.data(), MPI_BYTE, parallel::comm());
  std::vector<T> out(std::size_t(total) / sizeof(T));
  if (total) std::memcpy(static_cast<void*>(out.data()), buf.data(), std::size_t(total));
  if (from) {
    from->clear();
    for (int r = 0; r < P; ++r) from->insert(from->end(), std::size_t(counts[std::size_t(r)]) / sizeof(T), r);
  }
  return out;
}

std::int64_t sum_over_ranks(std::int64_t v) {
  std::int64_t out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_SUM, parallel::comm());
  return out;
}

ParticleRecord record_of(const ParticleStore& s, std::size_t k) {
  ParticleRecord r;
  r.pos = s.pos[k], r.vel = s.vel[k], r.ft = s.ft[k];
  r.mass = s.mass[k], r.inv_inertia = s.inv_inertia[k];
  for (int c = 0; c < 3; ++c) r.external[c] = s.external[k][c], r.reference[c] = s.reference[k][c];
  r.id = s.id[k], r.source = s.source[k], r.sort_cell = s.sort_cell[k];
  return r;
}

void put_record(ParticleStore& s, std::size_t k, const ParticleRecord& r) {
  s.pos[k] = r.pos, s.vel[k] = r.vel, s.ft[k] = r.ft;
  s.mass[k] = r.mass, s.inv_inertia[k] = r.inv_inertia;
  s.external[k] = {r.external[0], r.external[1], r.external[2]};
  s.reference[k] = {r.reference[0], r.reference[1], r.reference[2]};
  s.id[k] = r.id, s.source[k] = r.source, s.sort_cell[k] = r.sort_cell;
}

constexpr int kHistogramBins = 4096;

}  // namespace

RankGrid DemSolver::balanced_rank_grid(bool reduce) {
  // From the owned free particles (all of them when every rank holds the whole set: no reduce).
  const Eigen::Vector3d& lo = settings_.domain_lo;
  const Eigen::Vector3d& hi = settings_.domain_hi;
  std::vector<double> x, z;
  for (std::size_t k = 0; k < store_.n_free; ++k)
    if (is_owned(k)) x.push_back(store_.pos[k].x), z.push_back(store_.pos[k].z);
  if (grid_shape_.columns * grid_shape_.rows != ranks_) {
    if (settings_.rank_grid[0] > 0) {
      grid_shape_ = {settings_.rank_grid[0], settings_.rank_grid[1]};
    } else {
      // The shape from the bed's height (its particles' z range) and the box's width, once.
      double range[2] = {INFINITY, INFINITY};  // min z, -max z
      for (double v : z) range[0] = std::min(range[0], v), range[1] = std::min(range[1], -v);
      if (reduce) MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MIN, parallel::comm());
      const double height = std::isfinite(range[0]) ? std::max(-range[1] - range[0], 2.0 * r_max_) : hi.z() - lo.z();
      grid_shape_ = choose_grid_shape(ranks_, hi.x() - lo.x(), height, 2.0 * r_max_ + skin_);
    }
  }
  std::vector<std::int64_t> hx = x_histogram(x, lo.x(), hi.x(), kHistogramBins);
  if (reduce) MPI_Allreduce(MPI_IN_PLACE, hx.data(), int(hx.size()), MPI_INT64_T, MPI_SUM, parallel::comm());
  const int nc = grid_shape_.columns, nr = grid_shape_.rows;
  std::vector<std::int64_t> hz;
  if (nr > 1) {
    // Each column's z histogram, with the columns the x histogram gives.
    const SlabCuts columns = balanced_cuts(hx, lo.x(), hi.x(), nc);
    constexpr int kBinsZ = 1024;
    hz.assign(std::size_t(nc) * kBinsZ, 0);
    for (int c = 0; c < nc; ++c) {
      std::vector<double> zc;
      for (std::size_t q = 0; q < x.size(); ++q)
        if (columns.owner_of(x[q]) == c) zc.push_back(z[q]);
      const std::vector<std::int64_t> h = x_histogram(zc, lo.z(), hi.z(), kBinsZ);
      std::copy(h.begin(), h.end(), hz.begin() + std::ptrdiff_t(std::size_t(c) * kBinsZ));
    }
    if (reduce) MPI_Allreduce(MPI_IN_PLACE, hz.data(), int(hz.size()), MPI_INT64_T, MPI_SUM, parallel::comm());
  }
  return balanced_grid(hx, lo.x(), hi.x(), nc, hz, lo.z(), hi.z(), nr);
}

void DemSolver::keep_own_slab() {
  // Every rank holds the whole set here (initialise read it): the cuts from its counts need no
  // communication, and each rank keeps its box's free particles and every prescribed one.
  if (settings_.rank_grid[0] > 0 && settings_.rank_grid[0] * settings_.rank_grid[1] != ranks_)
    throw ConfigError("DEM: rank_grid " + std::to_string(settings_.rank_grid[0]) + " x " +
                      std::to_string(settings_.rank_grid[1]) + " does not make the run's " + std::to_string(ranks_) +
                      " ranks");
  store_.ghost.clear();  // every particle counts as this rank's for the cuts
  cuts_ = balanced_rank_grid(false);
  std::vector<std::uint32_t> keep;
  for (std::size_t k = 0; k < store_.n_free; ++k)
    if (cuts_.owner_of(store_.pos[k].x, store_.pos[k].z) == rank_) keep.push_back(std::uint32_t(k));
  const std::size_t n_owned = keep.size();
  for (std::size_t k = store_.n_free; k < store_.size(); ++k) keep.push_back(std::uint32_t(k));
  store_.permute(keep);  // permute takes any selection: new k <- old keep[k]
  store_.resize(keep.size());
  store_.n_free = n_owned;
  store_.ghost.assign(store_.size(), 0);
  owned_free_ = n_owned;
}

void DemSolver::redistribute(bool sort, std::vector<IdPairHistory>& pairs_out, std::vector<IdWallHistory>& walls_out) {
  ParticleStore& s = store_;
  const int P = ranks_, me = rank_;
  const std::size_t nf = s.n_free;

  // 1. The histories this rank knows to be right: those of pairs and walls of its own particles.
  struct LocalPair {
    std::uint32_t i, j;
    Vec3 xi;
  };
  std::vector<LocalPair> pairs;
  if (list_.row_start.size() == nf + 1)
    for (std::uint32_t i = 0; i < nf; ++i)
      for (std::uint32_t k = list_.row_start[i]; k < list_.row_start[i + 1]; ++k)
        if (!is_zero(list_.history[k]) && (is_owned(i) || is_owned(list_.nbr[k])))
          pairs.push_back({i, list_.nbr[k], list_.history[k]});
  std::vector<WallHistory> walls;
  for (const WallHistory& h : list_.wall_histories())
    if (h.particle < nf && is_owned(h.particle)) walls.push_back(h);

  // 2. New cuts when the owned counts drifted more than 10 % apart (any cuts give the same
  //    particles; they only set the balance).
  std::vector<std::int64_t> counts(static_cast<std::size_t>(P));
  const std::int64_t mine = std::int64_t(owned_free_);
  MPI_Allgather(&mine, 1, MPI_INT64_T, counts.data(), 1, MPI_INT64_T, parallel::comm());
  if (cuts_.ranks() != P || imbalanced(counts)) {
    cuts_ = balanced_rank_grid(true);
    ++rebalances_;
  }
  auto owner = [&](std::size_t k) { return cuts_.owner_of(s.pos[k].x, s.pos[k].z); };

  // 3. Particles to their owners, histories to the owners of either particle. The owned
  //    particles that stay are read from the store where they are (a record of every one, some
  //    200 bytes, cost two copies of the whole set and the page faults of fresh memory: most of
  //    a rebuild's time); only those that leave travel as records.
  std::vector<std::vector<ParticleRecord>> send(static_cast<std::size_t>(P));
  std::vector<std::uint32_t> stay;  // store indices, in store order
  stay.reserve(owned_free_);
  for (std::size_t k = 0; k < nf; ++k) {
    if (!is_owned(k)) continue;
    const int r = owner(k);
    if (r == me) stay.push_back(std::uint32_t(k));
    else send[std::size_t(r)].push_back(record_of(s, k));
  }
  const std::vector<ParticleRecord> arrived = exchange_all(send);
  // The owned particles o = 0 .. n_own - 1: those that stay, then those that arrived.
  const std::size_t n_stay = stay.size(), n_own = n_stay + arrived.size();
  std::vector<std::vector<IdPairHistory>> psend(static_cast<std::size_t>(P));
  pairs_out.clear();
  for (const LocalPair& p : pairs) {
    const IdPairHistory h{s.id[p.i], s.id[p.j], p.xi};
    const int a = owner(p.i), b = p.j < nf ? owner(p.j) : -1;
    (a == me ? pairs_out : psend[std::size_t(a)]).push_back(h);
    if (b >= 0 && b != a) (b == me ? pairs_out : psend[std::size_t(b)]).push_back(h);
  }
  {
    std::vector<IdPairHistory> got = exchange_all(psend);
    pairs_out.insert(pairs_out.end(), got.begin(), got.end());
  }
  std::vector<std::vector<IdWallHistory>> wsend(static_cast<std::size_t>(P));
  walls_out.clear();
  for (const WallHistory& w : walls) {
    const int a = owner(w.particle);
    (a == me ? walls_out : wsend[std::size_t(a)]).push_back({s.id[w.particle], w.wall, w.xi});
  }
  {
    std::vector<IdWallHistory> got = exchange_all(wsend);
    walls_out.insert(walls_out.end(), got.begin(), got.end());
  }

  // 4. Ghosts: copies of the owned particles for every rank whose slab lies within a cutoff.
  const double reach = 2.0 * r_max_ + skin_;
  std::vector<std::vector<ParticleRecord>> gsend(static_cast<std::size_t>(P));
  std::vector<int> near;
  auto owned_pos = [&](std::size_t o) -> const PosRad& { return o < n_stay ? s.pos[stay[o]] : arrived[o - n_stay].pos; };
  for (std::size_t o = 0; o < n_own; ++o) {
    near.clear();
    const PosRad& p = owned_pos(o);
    cuts_.ranks_within(p.x, p.z, reach, me, near);
    if (near.empty()) continue;
    const ParticleRecord r = o < n_stay ? record_of(s, stay[o]) : arrived[o - n_stay];
    for (int q : near) gsend[std::size_t(q)].push_back(r);
  }
  std::vector<int> ghost_from;
  const std::vector<ParticleRecord> ghosts = exchange_all(gsend, &ghost_from);

  // 5. The new store: owned and ghosts in (sort_cell, id) order, then the prescribed block.
  //    Entry o of the new particles: owned (o < n_own, as above), then the ghosts.
  const std::size_t n_all = n_own + ghosts.size();
  auto record_at = [&](std::size_t o) {
    return o < n_stay ? record_of(s, stay[o]) : o < n_own ? arrived[o - n_stay] : ghosts[o - n_own];
  };
  // Sorted by compact keys, not through the records (a record is some 200 bytes: comparing
  // through them misses the cache at every step of the sort). A sort gives every particle the
  // cell it is in now.
  struct Key {
    std::uint32_t cell, at;
    std::uint64_t id;
  };
  std::vector<Key> keys(n_all);
  for (std::size_t o = 0; o < n_all; ++o) {
    const PosRad& p = o < n_own ? owned_pos(o) : ghosts[o - n_own].pos;
    const std::uint32_t cell = sort ? grid_.cell_of(p.x, p.y, p.z)
                               : o < n_stay ? s.sort_cell[stay[o]]
                               : o < n_own  ? arrived[o - n_stay].sort_cell
                                            : ghosts[o - n_own].sort_cell;
    const std::uint64_t id = o < n_stay ? s.id[stay[o]] : o < n_own ? arrived[o - n_stay].id : ghosts[o - n_own].id;
    keys[o] = {cell, std::uint32_t(o), id};
  }
  std::sort(keys.begin(), keys.end(),
            [](const Key& a, const Key& b) { return a.cell != b.cell ? a.cell < b.cell : a.id < b.id; });

  // The new store in the memory of the one before last (kept in spare_store_): a rebuild then
  // touches no fresh pages, which cost the kernel a page fault and a zeroing each.
  ParticleStore ns = std::move(spare_store_);
  const std::size_t n_presc = s.size() - nf;
  ns.resize(n_all + n_presc);
  ns.ghost.assign(ns.size(), 0);
  ns.n_free = n_all;
  ns.has_external = s.has_external;
  ghost_recv_.assign(std::size_t(P), {});
  ghost_send_.assign(std::size_t(P), {});
  for (std::size_t k = 0; k < n_all; ++k) {
    const std::uint32_t o = keys[k].at;
    ParticleRecord r = record_at(o);
    r.sort_cell = keys[k].cell;
    put_record(ns, k, r);
    const bool is_ghost = o >= n_own;
    ns.ghost[k] = is_ghost ? 1 : 0;
    if (is_ghost) {
      ghost_recv_[std::size_t(ghost_from[o - n_own])].push_back(std::uint32_t(k));
    } else {
      near.clear();
      cuts_.ranks_within(r.pos.x, r.pos.z, reach, me, near);
      for (int q : near) ghost_send_[std::size_t(q)].push_back(std::uint32_t(k));
    }
  }
  // The prescribed particles: every rank has all of them, placed by their law.
  std::vector<std::uint32_t> presc(n_presc);
  std::iota(presc.begin(), presc.end(), std::uint32_t(nf));
  if (sort) {
    for (std::size_t k = nf; k < s.size(); ++k) s.sort_cell[k] = grid_.cell_of(s.pos[k].x, s.pos[k].y, s.pos[k].z);
    std::sort(presc.begin(), presc.end(), [&](std::uint32_t a, std::uint32_t b) {
      return s.sort_cell[a] != s.sort_cell[b] ? s.sort_cell[a] < s.sort_cell[b] : s.id[a] < s.id[b];
    });
  }
  for (std::size_t q = 0; q < n_presc; ++q) {
    const std::size_t k = ns.n_free + q;
    put_record(ns, k, record_of(s, presc[q]));
  }
  spare_store_ = std::move(store_);
  store_ = std::move(ns);
  owned_free_ = n_own;
  send_buffer_.assign(std::size_t(P), {});
  recv_buffer_.assign(std::size_t(P), {});
}

void DemSolver::finish_distributed_build(std::vector<IdPairHistory>& pairs, std::vector<IdWallHistory>& walls) {
  const ParticleStore& s = store_;
  // Store index by id: a table over the ids where they are dense (the usual case: ids are the
  // packing's order), a hash map otherwise.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::uint64_t max_id = 0;
  for (std::size_t k = 0; k < s.size(); ++k) max_id = std::max(max_id, s.id[k]);
  const bool dense = max_id < 8 * std::uint64_t(std::max<std::size_t>(total_particles_, s.size())) + 1024;
  std::unordered_map<std::uint64_t, std::uint32_t> sparse;
  if (dense) {
    index_of_id_.assign(std::size_t(max_id) + 1, kNone);
    for (std::size_t k = 0; k < s.size(); ++k) index_of_id_[std::size_t(s.id[k])] = std::uint32_t(k);
  } else {
    sparse.reserve(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) sparse.emplace(s.id[k], std::uint32_t(k));
  }
  auto index_of = [&](std::uint64_t id) -> std::uint32_t {
    if (dense) return id <= max_id ? index_of_id_[std::size_t(id)] : kNone;
    const auto it = sparse.find(id);
    return it == sparse.end() ? kNone : it->second;
  };
  std::vector<PairHistory> ph;
  ph.reserve(pairs.size());
  for (const IdPairHistory& h : pairs) {
    const std::uint32_t a = index_of(h.a), b = index_of(h.b);
    if (a != kNone && b != kNone) ph.push_back({a, b, h.xi});
  }
  std::vector<WallHistory> wh;
  wh.reserve(walls.size());
  for (const IdWallHistory& h : walls)
    if (const std::uint32_t a = index_of(h.id); a != kNone) wh.push_back({a, std::uint16_t(h.wall), h.xi});
  list_.restore(std::move(ph), std::move(wh));

  // What all ranks decide from: exact reductions.
  if (!list_.wall_clearance.empty())
    MPI_Allreduce(MPI_IN_PLACE, list_.wall_clearance.data(), int(list_.wall_clearance.size()), MPI_DOUBLE, MPI_MIN,
                  parallel::comm());
  // The skin's counts over the rows of owned particles (each pair's row is its first particle's,
  // which one rank owns), as the build counted them.
  std::int64_t v[3] = {std::int64_t(list_.own_candidates), std::int64_t(list_.own_candidates_half_skin),
                      std::int64_t(owned_free_)};
  MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_INT64_T, MPI_SUM, parallel::comm());
  global_candidates_ = std::size_t(v[0]), global_half_skin_ = std::size_t(v[1]), global_free_ = std::size_t(v[2]);
}

void DemSolver::exchange_ghosts() {
  // Positions and velocities (9 doubles) of the owned particles that are ghosts elsewhere, in store
  // order, which is the receiver's order of its ghosts too.
  const int P = ranks_;
  std::vector<MPI_Request> req;
  req.reserve(static_cast<std::size_t>(2 * P));
  for (int r = 0; r < P; ++r) {
    const auto& idx = ghost_recv_[std::size_t(r)];
    if (idx.empty()) continue;
    recv_buffer_[std::size_t(r)].resize(9 * idx.size());
    req.emplace_back();
    MPI_Irecv(recv_buffer_[std::size_t(r)].data(), int(9 * idx.size()), MPI_DOUBLE, r, 71, parallel::comm(), &req.back());
  }
  for (int r = 0; r < P; ++r) {
    const auto& idx = ghost_send_[std::size_t(r)];
    if (idx.empty()) continue;
    std::vector<double>& b = send_buffer_[std::size_t(r)];
    b.resize(9 * idx.size());
    for (std::size_t q = 0; q < idx.size(); ++q) {
      const PosRad& p = store_.pos[idx[q]];
      const VelSpin& v = store_.vel[idx[q]];
      const double e[9] = {p.x, p.y, p.z, v.vx, v.vy, v.vz, v.wx, v.wy, v.wz};
      std::copy_n(e, 9, &b[9 * q]);
    }
    req.emplace_back();
    MPI_Isend(b.data(), int(b.size()), MPI_DOUBLE, r, 71, parallel::comm(), &req.back());
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (int r = 0; r < P; ++r) {
    const auto& idx = ghost_recv_[std::size_t(r)];
    const std::vector<double>& b = recv_buffer_[std::size_t(r)];
    for (std::size_t q = 0; q < idx.size(); ++q) {
      PosRad& p = store_.pos[idx[q]];
      VelSpin& v = store_.vel[idx[q]];
      const double* e = &b[9 * q];
      p.x = e[0], p.y = e[1], p.z = e[2];
      v.vx = e[3], v.vy = e[4], v.vz = e[5], v.wx = e[6], v.wy = e[7], v.wz = e[8];
      store_.ft[idx[q]] = {0, 0, 0, 0, 0, 0};  // what the pair loop adds to a ghost is never used
    }
  }
}

void DemSolver::reduce_box(DisplacementBox& box) const {
  if (owned_free_ == 0) {  // nothing of this rank's in the box (one rank's empty box is zero)
    for (int c = 0; c < 3; ++c) box.lo[c] = INFINITY, box.hi[c] = -INFINITY;
    box.reach[0] = box.reach[1] = 0.0;
  }
  double mine[9] = {box.lo[0], box.lo[1], box.lo[2], box.hi[0], box.hi[1], box.hi[2], box.reach[0], box.reach[1],
                    box.finite ? 1.0 : 0.0};
  std::vector<double> all(static_cast<std::size_t>(9 * ranks_));
  MPI_Allgather(mine, 9, MPI_DOUBLE, all.data(), 9, MPI_DOUBLE, parallel::comm());
  std::vector<DisplacementBox> parts(static_cast<std::size_t>(ranks_));
  for (int r = 0; r < ranks_; ++r) {
    const double* e = &all[std::size_t(9 * r)];
    DisplacementBox& p = parts[std::size_t(r)];
    for (int c = 0; c < 3; ++c) p.lo[c] = e[c], p.hi[c] = e[3 + c];
    p.reach[0] = e[6], p.reach[1] = e[7];
    p.finite = e[8] != 0.0;
  }
  box = merge_boxes(parts);  // exact: minima, maxima and the two largest reaches
}


namespace {
// A particle's state as it travels to the ParticleSet: its index there (exact in a double), then
// position, velocity, angular velocity, force and torque.
using ParticleState = std::array<double, 16>;
void put_state(ParticleSet& ps, const ParticleState& e) {
  const std::size_t i = std::size_t(e[0]);
  ps.position[i] = {e[1], e[2], e[3]};
  ps.velocity[i] = {e[4], e[5], e[6]};
  ps.angular_velocity[i] = {e[7], e[8], e[9]};
  ps.force[i] = {e[10], e[11], e[12]};
  ps.torque[i] = {e[13], e[14], e[15]};
}
}  // namespace

void DemSolver::prepare_particle_set(ParticleSet& ps) const {
  const std::size_t n = total_particles_;
  if (ps.n_owned != n || ps.position.size() < n || ps.velocity.size() < n || ps.angular_velocity.size() < n)
    throw RunError("DEM: copy_to() into a particle set of a different size");
  ps.force.resize(std::max(ps.force.size(), n));
  ps.torque.resize(std::max(ps.torque.size(), n));
  ps.split_over_ranks = true;
  ps.share.clear();
}

std::vector<std::array<double, 16>> DemSolver::own_states() const {
  std::vector<ParticleState> mine;
  mine.reserve(owned_free_);
  for (std::size_t k = 0; k < store_.n_free; ++k) {
    if (!is_owned(k)) continue;
    const PosRad& p = store_.pos[k];
    Eigen::Vector3d v, w;
    if (half_step_) {
      whole_step_velocity(store_, k, settings_.dt, v, w);
    } else {
      const VelSpin& u = store_.vel[k];
      v = {u.vx, u.vy, u.vz}, w = {u.wx, u.wy, u.wz};
    }
    const ForceTorque& f = store_.ft[k];
    mine.push_back({double(store_.source[k]), p.x, p.y, p.z, v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), f.fx, f.fy, f.fz,
                    f.tx, f.ty, f.tz});
  }
  return mine;
}

void DemSolver::copy_prescribed_to(ParticleSet& ps, bool only_mine) const {
  // Every rank holds every prescribed particle; each is the share of the rank whose subdomain
  // holds it.
  const Eigen::Vector3d prescribed_velocity = prescribed_.law->at(time()).velocity * prescribed_.axis;
  for (std::size_t k = store_.n_free; k < store_.size(); ++k) {
    const int owner = cuts_.owner_of(store_.pos[k].x, store_.pos[k].z);
    if (only_mine && owner != rank_) continue;
    const std::size_t i = store_.source[k];
    ps.position[i] = {store_.pos[k].x, store_.pos[k].y, store_.pos[k].z};
    if (owner == rank_) ps.share.push_back(std::uint32_t(i));
    ps.velocity[i] = prescribed_velocity;
    ps.angular_velocity[i].setZero();
    ps.force[i].setZero();
    ps.torque[i].setZero();
  }
}

void DemSolver::copy_to_from_ranks(ParticleSet& ps) const {
  prepare_particle_set(ps);
  std::vector<int> from;
  const std::vector<ParticleState> all = gather_all(own_states(), &from);
  for (std::size_t q = 0; q < all.size(); ++q) {
    put_state(ps, all[q]);
    if (from[q] == rank_) ps.share.push_back(std::uint32_t(all[q][0]));  // in this rank's store order
  }
  copy_prescribed_to(ps, false);
}

void DemSolver::copy_share_to(ParticleSet& ps) const {
  // The same entries, values and order as this rank's share in copy_to_from_ranks, written in
  // place: the rest of the set keeps whatever it held (only readers of their share read it).
  prepare_particle_set(ps);
  for (const ParticleState& e : own_states()) {
    put_state(ps, e);
    ps.share.push_back(std::uint32_t(e[0]));
  }
  copy_prescribed_to(ps, true);
}

void DemSolver::count_contacts_over_ranks(std::vector<std::uint16_t>& out) const {
  // An owned particle's pairs are all here (each once); a prescribed particle's are counted from
  // the rows of owned particles only, then summed over ranks.
  std::vector<std::uint32_t> n(total_particles_, 0);
  for (std::uint32_t i = 0; i + 1 < list_.row_start.size(); ++i) {
    const bool own_i = is_owned(i);
    for (std::uint32_t k = list_.row_start[i]; k < list_.row_start[i + 1]; ++k) {
      if (!pair_entry_touching(i, k)) continue;
      const std::uint32_t j = list_.nbr[k];
      if (own_i) ++n[store_.source[i]];
      if (is_owned(j) || (j >= store_.n_free && own_i)) ++n[store_.source[j]];
    }
  }
  for (std::size_t k = 0; k < list_.wall_particle.size(); ++k)
    if (is_owned(list_.wall_particle[k]) && wall_entry_touching(k)) ++n[store_.source[list_.wall_particle[k]]];
  MPI_Allreduce(MPI_IN_PLACE, n.data(), int(n.size()), MPI_UINT32_T, MPI_SUM, parallel::comm());
  out.assign(total_particles_, 0);
  for (std::size_t i = 0; i < n.size(); ++i) out[i] = std::uint16_t(std::min<std::uint32_t>(n[i], 65535));
}

std::size_t DemSolver::count_outside_over_ranks() const {
  std::int64_t c = 0;
  const Eigen::Vector3d& lo = settings_.domain_lo;
  const Eigen::Vector3d& hi = settings_.domain_hi;
  // As count_outside: free and prescribed particles (the prescribed ones, on every rank, counted by rank 0).
  for (std::size_t k = 0; k < store_.size(); ++k) {
    if (k < store_.n_free ? !is_owned(k) : rank_ != 0) continue;
    const PosRad& p = store_.pos[k];
    const bool inside = p.x >= lo.x() && p.x <= hi.x() && p.y >= lo.y() && p.y <= hi.y() && p.z >= lo.z() && p.z <= hi.z();
    c += !inside;
  }
  return std::size_t(sum_over_ranks(c));
}



void DemSolver::gather_state(ParticleStore& g, std::vector<Eigen::Vector3d>& built, std::vector<PairHistory>& pairs,
                             std::vector<WallHistory>& walls) const {
  struct Saved {
    ParticleRecord r;
    double built[3];
  };
  std::vector<Saved> mine;
  mine.reserve(owned_free_);
  for (std::size_t k = 0; k < store_.n_free; ++k)
    if (is_owned(k)) {
      Saved v;
      v.r = record_of(store_, k);
      for (int c = 0; c < 3; ++c) v.built[c] = list_.built_at[k][c];
      mine.push_back(v);
    }
  std::vector<Saved> all = gather_all(mine);
  std::sort(all.begin(), all.end(), [](const Saved& a, const Saved& b) {
    return a.r.sort_cell != b.r.sort_cell ? a.r.sort_cell < b.r.sort_cell : a.r.id < b.r.id;
  });
  const std::size_t n_presc = store_.size() - store_.n_free;
  g = ParticleStore{};
  g.resize(all.size() + n_presc);
  g.n_free = all.size();
  built.resize(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    put_record(g, k, all[k].r);
    built[k] = {all[k].built[0], all[k].built[1], all[k].built[2]};
    g.has_external = g.has_external || !g.external[k].isZero(0.0);
  }
  for (std::size_t q = 0; q < n_presc; ++q) put_record(g, g.n_free + q, record_of(store_, store_.n_free + q));

  // Histories from the rows of owned particles (each pair's row is its first particle's): each
  // pair once, oriented as on one rank.
  std::vector<IdPairHistory> hp;
  for (std::uint32_t i = 0; i < store_.n_free; ++i)
    if (is_owned(i))
      for (std::uint32_t k = list_.row_start[i]; k < list_.row_start[i + 1]; ++k)
        if (!is_zero(list_.history[k])) hp.push_back({store_.id[i], store_.id[list_.nbr[k]], list_.history[k]});
  std::vector<IdWallHistory> hw;
  for (const WallHistory& h : list_.wall_histories())
    if (is_owned(h.particle)) hw.push_back({store_.id[h.particle], h.wall, h.xi});
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  index.reserve(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) index.emplace(g.id[k], std::uint32_t(k));
  pairs.clear();
  for (const IdPairHistory& h : gather_all(hp)) pairs.push_back({index.at(h.a), index.at(h.b), h.xi});
  std::sort(pairs.begin(), pairs.end(),
            [](const PairHistory& a, const PairHistory& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  walls.clear();
  for (const IdWallHistory& h : gather_all(hw)) walls.push_back({index.at(h.id), std::uint16_t(h.wall), h.xi});
  std::sort(walls.begin(), walls.end(), [](const WallHistory& a, const WallHistory& b) {
    return a.particle != b.particle ? a.particle < b.particle : a.wall < b.wall;
  });
}


void DemSolver::owned_contacts(std::size_t& pairs, std::size_t& walls) const {
  pairs = walls = 0;
  for (std::uint32_t i = 0; i + 1 < list_.row_start.size(); ++i)
    if (is_owned(i))
      for (std::uint32_t k = list_.row_start[i]; k < list_.row_start[i + 1]; ++k) pairs += pair_entry_touching(i, k);
  for (std::size_t k = 0; k < list_.wall_particle.size(); ++k)
    walls += is_owned(list_.wall_particle[k]) && wall_entry_touching(k);
}


bool DemSolver::any_rank(bool mine) const {
  int v = mine ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, parallel::comm());
  return v != 0;
}

std::string DemSolver::message_of_lowest_rank(const std::string& mine) const {
  int from = mine.empty() ? ranks_ : rank_;
  MPI_Allreduce(MPI_IN_PLACE, &from, 1, MPI_INT, MPI_MIN, parallel::comm());
  if (from == ranks_) return "DEM: a failure on another rank";  // no rank had words for it
  int length = rank_ == from ? int(mine.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, from, parallel::comm());
  std::string text = rank_ == from ? mine : std::string(std::size_t(length), ' ');
  MPI_Bcast(text.data(), length, MPI_CHAR, from, parallel::comm());
  return text;
}

void DemSolver::fail_on_every_rank(const std::string& mine) const {
  throw RunErrorOnEveryRank(message_of_lowest_rank(mine));
}

}  // namespace vb::dem
