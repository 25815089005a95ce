#include "components/coupling/rank_sums.hpp"

#include <algorithm>

namespace vb::gas {

namespace {

// g(index in f, position in the box's packed order) over the box, i fastest.
template <class G>
void for_box(const GridField& f, const NodeBox& b, G&& g) {
  std::size_t q = 0;
  for (int k = b.lo[2]; k < b.hi[2]; ++k)
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      const std::size_t row = f.index(b.lo[0], j, k);
      for (int i = 0; i < b.hi[0] - b.lo[0]; ++i) g(row + std::size_t(i), q++);
    }
}

}  // namespace

std::size_t NodeBox::size() const {
  if (empty()) return 0;
  return std::size_t(hi[0] - lo[0]) * std::size_t(hi[1] - lo[1]) * std::size_t(hi[2] - lo[2]);
}

NodeBox overlap(const NodeBox& a, const NodeBox& b) {
  NodeBox o;
  for (int d = 0; d < 3; ++d) o.lo[d] = std::max(a.lo[d], b.lo[d]), o.hi[d] = std::min(a.hi[d], b.hi[d]);
  return o.empty() ? NodeBox{} : o;
}

NodeBox nonzero_box(const GridField& f) {
  const int h = f.grid.halo;
  NodeBox r;
  for (int d = 0; d < 3; ++d) r.lo[d] = f.grid.cells[d] + h, r.hi[d] = -h;
  for (int k = -h; k < f.grid.cells[2] + h; ++k)
    for (int j = -h; j < f.grid.cells[1] + h; ++j)
      for (int i = -h; i < f.grid.cells[0] + h; ++i)
        if (f(i, j, k) != 0.0) {
          const int n[3] = {i, j, k};
          for (int d = 0; d < 3; ++d) r.lo[d] = std::min(r.lo[d], n[d]), r.hi[d] = std::max(r.hi[d], n[d] + 1);
        }
  return r.empty() ? NodeBox{} : r;
}

NodeBox owned_box(const GridField& f, const std::array<std::array<int, 2>, 3>& box) {
  const int h = f.grid.halo;
  NodeBox r;
  for (int d = 0; d < 3; ++d)
    r.lo[d] = std::max(box[std::size_t(d)][0], -h), r.hi[d] = std::min(box[std::size_t(d)][1], f.grid.cells[d] + h);
  return r.empty() ? NodeBox{} : r;
}

std::vector<double> pack_box(const GridField& f, const NodeBox& b) {
  std::vector<double> v(b.size());
  if (b.empty()) return v;
  for_box(f, b, [&](std::size_t at, std::size_t q) { v[q] = f.values[at]; });
  return v;
}

void add_packed(const GridField& f, const NodeBox& from, const double* v, const NodeBox& into, double* acc) {
  (void)f;
  if (from.empty()) return;
  const std::size_t ni = std::size_t(into.hi[0] - into.lo[0]), nj = std::size_t(into.hi[1] - into.lo[1]);
  std::size_t q = 0;
  for (int k = from.lo[2]; k < from.hi[2]; ++k)
    for (int j = from.lo[1]; j < from.hi[1]; ++j) {
      double* line = acc + (std::size_t(k - into.lo[2]) * nj + std::size_t(j - into.lo[1])) * ni;
      for (int i = from.lo[0]; i < from.hi[0]; ++i) line[i - into.lo[0]] += v[q++];
    }
}

void unpack_box(GridField& f, const NodeBox& b, const double* v) {
  if (b.empty()) return;
  for_box(f, b, [&](std::size_t at, std::size_t q) { f.values[at] = v[q]; });
}

void sum_onto_boxes(const std::vector<GridField*>& fields, const RankBoxes& boxes, MPI_Comm comm) {
  int me = 0, P = 1;
  MPI_Comm_rank(comm, &me);
  MPI_Comm_size(comm, &P);
  const std::size_t nf = fields.size();
  // Every rank's box of every field with a part of the sum in it.
  std::vector<int> mine(6 * nf), all(6 * nf * std::size_t(P));
  for (std::size_t n = 0; n < nf; ++n) {
    const NodeBox e = nonzero_box(*fields[n]);
    for (int d = 0; d < 3; ++d) mine[6 * n + std::size_t(d)] = e.lo[d], mine[6 * n + 3 + std::size_t(d)] = e.hi[d];
  }
  MPI_Allgather(mine.data(), int(6 * nf), MPI_INT, all.data(), int(6 * nf), MPI_INT, comm);
  auto extent = [&](int r, std::size_t n) {
    const std::size_t at = 6 * (std::size_t(r) * nf + n);
    NodeBox b;
    for (int d = 0; d < 3; ++d) b.lo[d] = all[at + std::size_t(d)], b.hi[d] = all[at + 3 + std::size_t(d)];
    return b;
  };
  auto owned = [&](int r, const GridField& f) {
    return r < int(boxes.box.size()) ? owned_box(f, boxes.box[std::size_t(r)]) : NodeBox{};
  };

  // Parts out to the owners, parts in from the ranks whose particles reach this rank's nodes:
  // one message per pair of ranks and field with nodes in common.
  std::vector<std::vector<double>> out, in;
  std::vector<MPI_Request> req;
  struct Part {
    int rank;
    std::size_t field;
    NodeBox nodes;
    std::size_t buffer;
  };
  std::vector<Part> parts_in;
  for (std::size_t n = 0; n < nf; ++n) {
    const NodeBox own = owned(me, *fields[n]);
    for (int r = 0; r < P; ++r) {
      if (r == me) continue;
      const NodeBox got = overlap(extent(r, n), own);
      if (got.empty()) continue;
      in.push_back(std::vector<double>(got.size()));
      parts_in.push_back({r, n, got, in.size() - 1});
    }
  }
  req.reserve(2 * nf * std::size_t(P));
  for (const Part& p : parts_in) {
    req.emplace_back();
    MPI_Irecv(in[p.buffer].data(), int(in[p.buffer].size()), MPI_DOUBLE, p.rank, int(721 + p.field), comm, &req.back());
  }
  for (std::size_t n = 0; n < nf; ++n) {
    const NodeBox e = extent(me, n);
    for (int r = 0; r < P; ++r) {
      if (r == me) continue;
      const NodeBox give = overlap(e, owned(r, *fields[n]));
      if (give.empty()) continue;
      out.push_back(pack_box(*fields[n], give));
      req.emplace_back();
      MPI_Isend(out.back().data(), int(out.back().size()), MPI_DOUBLE, r, int(721 + n), comm, &req.back());
    }
  }
  // (A send's buffer stays where it is while `out` grows: moving a vector keeps its heap block.)
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);

  // Each owned node's total: the parts added in rank order, this rank's at its place.
  for (std::size_t n = 0; n < nf; ++n) {
    GridField& f = *fields[n];
    const NodeBox own = owned(me, f);
    if (own.empty()) continue;
    std::vector<double> acc(own.size(), 0.0);
    const NodeBox self = overlap(extent(me, n), own);
    const std::vector<double> self_part = pack_box(f, self);
    for (int r = 0; r < P; ++r) {
      if (r == me) {
        add_packed(f, self, self_part.data(), own, acc.data());
        continue;
      }
      for (const Part& p : parts_in)
        if (p.rank == r && p.field == n) add_packed(f, p.nodes, in[p.buffer].data(), own, acc.data());
    }
    unpack_box(f, own, acc.data());
  }
}

}  // namespace vb::gas
