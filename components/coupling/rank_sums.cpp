#include "components/coupling/rank_sums.hpp"

#include <algorithm>
#include <array>

namespace vb::gas {

namespace {

// The node ranges of f's three axes (halo included), with `axis` cut to r.
std::array<std::array<int, 2>, 3> box_of(const GridField& f, int axis, LayerRange r) {
  std::array<std::array<int, 2>, 3> b;
  for (int d = 0; d < 3; ++d) b[std::size_t(d)] = {-f.grid.halo, f.grid.cells[d] + f.grid.halo};
  b[std::size_t(axis)] = {r.lo, r.hi};
  return b;
}

// g(index in f, position in the box's packed order) over the box, i fastest.
template <class G>
void for_box(const GridField& f, const std::array<std::array<int, 2>, 3>& b, G&& g) {
  std::size_t q = 0;
  for (int k = b[2][0]; k < b[2][1]; ++k)
    for (int j = b[1][0]; j < b[1][1]; ++j) {
      const std::size_t row = f.index(b[0][0], j, k);
      for (int i = 0; i < b[0][1] - b[0][0]; ++i) g(row + std::size_t(i), q++);
    }
}

std::size_t layer_values(const GridField& f, int axis, LayerRange r) {
  if (r.empty()) return 0;
  const auto b = box_of(f, axis, r);
  return std::size_t(b[0][1] - b[0][0]) * std::size_t(b[1][1] - b[1][0]) * std::size_t(b[2][1] - b[2][0]);
}

}  // namespace

LayerRange nonzero_layers(const GridField& f, int axis) {
  const int h = f.grid.halo;
  LayerRange r{f.grid.cells[axis] + h, -h};
  const std::array<std::array<int, 2>, 3> b = box_of(f, axis, {-h, f.grid.cells[axis] + h});
  for (int k = b[2][0]; k < b[2][1]; ++k)
    for (int j = b[1][0]; j < b[1][1]; ++j)
      for (int i = b[0][0]; i < b[0][1]; ++i)
        if (f(i, j, k) != 0.0) {
          const int n = axis == 0 ? i : axis == 1 ? j : k;
          r.lo = std::min(r.lo, n), r.hi = std::max(r.hi, n + 1);
        }
  return r.empty() ? LayerRange{0, 0} : r;
}

LayerRange owned_layers(const GridField& f, int axis, std::array<int, 2> span) {
  const int h = f.grid.halo;
  LayerRange r{std::max(span[0], -h), std::min(span[1], f.grid.cells[axis] + h)};
  return r.empty() ? LayerRange{0, 0} : r;
}

std::vector<double> pack_layers(const GridField& f, int axis, LayerRange r) {
  std::vector<double> v;
  if (r.empty()) return v;
  const auto b = box_of(f, axis, r);
  v.resize(layer_values(f, axis, r));
  for_box(f, b, [&](std::size_t at, std::size_t q) { v[q] = f.values[at]; });
  return v;
}

void add_packed(const GridField& f, int axis, LayerRange from, const double* v, LayerRange into, double* acc) {
  if (from.empty()) return;
  const auto bi = box_of(f, axis, into), bf = box_of(f, axis, from);
  const std::size_t ni = std::size_t(bi[0][1] - bi[0][0]), nj = std::size_t(bi[1][1] - bi[1][0]);
  std::size_t q = 0;
  for (int k = bf[2][0]; k < bf[2][1]; ++k)
    for (int j = bf[1][0]; j < bf[1][1]; ++j) {
      double* line = acc + (std::size_t(k - bi[2][0]) * nj + std::size_t(j - bi[1][0])) * ni;
      for (int i = bf[0][0]; i < bf[0][1]; ++i) line[i - bi[0][0]] += v[q++];
    }
}

void unpack_layers(GridField& f, int axis, LayerRange r, const double* v) {
  if (r.empty()) return;
  for_box(f, box_of(f, axis, r), [&](std::size_t at, std::size_t q) { f.values[at] = v[q]; });
}

void sum_onto_owners(const std::vector<GridField*>& fields, const RankSpans& spans, MPI_Comm comm) {
  int me = 0, P = 1;
  MPI_Comm_rank(comm, &me);
  MPI_Comm_size(comm, &P);
  const int a = spans.axis;
  const std::size_t nf = fields.size();
  // Every rank's layers of every field with a part of the sum in them.
  std::vector<int> mine(2 * nf), all(2 * nf * std::size_t(P));
  for (std::size_t n = 0; n < nf; ++n) {
    const LayerRange e = nonzero_layers(*fields[n], a);
    mine[2 * n] = e.lo, mine[2 * n + 1] = e.hi;
  }
  MPI_Allgather(mine.data(), int(2 * nf), MPI_INT, all.data(), int(2 * nf), MPI_INT, comm);
  auto extent = [&](int r, std::size_t n) {
    const std::size_t at = 2 * (std::size_t(r) * nf + n);
    return LayerRange{all[at], all[at + 1]};
  };
  auto overlap = [](LayerRange x, LayerRange y) {
    LayerRange o{std::max(x.lo, y.lo), std::min(x.hi, y.hi)};
    return o.empty() ? LayerRange{0, 0} : o;
  };
  auto span_of = [&](int r) { return r < int(spans.span.size()) ? spans.span[std::size_t(r)] : std::array<int, 2>{0, 0}; };

  // Parts out to the owners, parts in from the ranks whose particles reach this rank's layers:
  // one message per pair of ranks and field with layers in common.
  std::vector<std::vector<double>> out, in;
  std::vector<MPI_Request> req;
  struct Part {
    int rank;
    std::size_t field;
    LayerRange layers;
    std::size_t buffer;
  };
  std::vector<Part> parts_in;
  for (std::size_t n = 0; n < nf; ++n) {
    const LayerRange own = owned_layers(*fields[n], a, span_of(me));
    for (int r = 0; r < P; ++r) {
      if (r == me) continue;
      const LayerRange got = overlap(extent(r, n), own);
      if (got.empty()) continue;
      in.push_back(std::vector<double>(layer_values(*fields[n], a, got)));
      parts_in.push_back({r, n, got, in.size() - 1});
    }
  }
  req.reserve(2 * nf * std::size_t(P));
  for (const Part& p : parts_in) {
    req.emplace_back();
    MPI_Irecv(in[p.buffer].data(), int(in[p.buffer].size()), MPI_DOUBLE, p.rank, int(721 + p.field), comm, &req.back());
  }
  for (std::size_t n = 0; n < nf; ++n) {
    const LayerRange e = extent(me, n);
    for (int r = 0; r < P; ++r) {
      if (r == me) continue;
      const LayerRange give = overlap(e, owned_layers(*fields[n], a, span_of(r)));
      if (give.empty()) continue;
      out.push_back(pack_layers(*fields[n], a, give));
      req.emplace_back();
      MPI_Isend(out.back().data(), int(out.back().size()), MPI_DOUBLE, r, int(721 + n), comm, &req.back());
    }
  }
  // (A send's buffer stays where it is while `out` grows: moving a vector keeps its heap block.)
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);

  // Each owned layer's total: the parts added in rank order, this rank's at its place.
  for (std::size_t n = 0; n < nf; ++n) {
    GridField& f = *fields[n];
    const LayerRange own = owned_layers(f, a, span_of(me));
    if (own.empty()) continue;
    std::vector<double> acc(layer_values(f, a, own), 0.0);
    const LayerRange self = overlap(extent(me, n), own);
    const std::vector<double> self_part = pack_layers(f, a, self);
    for (int r = 0; r < P; ++r) {
      if (r == me) {
        add_packed(f, a, self, self_part.data(), own, acc.data());
        continue;
      }
      for (const Part& p : parts_in)
        if (p.rank == r && p.field == n) add_packed(f, a, p.layers, in[p.buffer].data(), own, acc.data());
    }
    unpack_layers(f, a, own, acc.data());
  }
}

}  // namespace vb::gas
