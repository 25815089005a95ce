#include "components/gas/gas_solver.hpp"
#include "components/gas/gas_solver_impl.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "components/gas/kernels/finite_volume.hpp"
#include "framework/core/errors.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb::gas {

using detail::MomentumLink;
using detail::MomentumRow;
using detail::PressureFace;
using detail::PressureLink;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Sets Eigen's thread count for a scope and restores it.
class EigenThreadScope {
 public:
  explicit EigenThreadScope(int n) : saved_(Eigen::nbThreads()), active_(n > 0) {
    if (active_) Eigen::setNbThreads(n);
  }
  ~EigenThreadScope() {
    if (active_) Eigen::setNbThreads(saved_);
  }
  EigenThreadScope(const EigenThreadScope&) = delete;
  EigenThreadScope& operator=(const EigenThreadScope&) = delete;

 private:
  int saved_;
  bool active_;
};

constexpr int kLinkAxis[6] = {0, 0, 1, 1, 2, 2};
constexpr int kLinkSide[6] = {-1, 1, -1, 1, -1, 1};

}  // namespace

// Each row's RowPattern (row_kernels.hpp) and the runs of consecutive rows that share one.
// A row whose entries are not each written once (two links onto one column, a periodic axis of
// one or two nodes) gets none: the scalar loop assembles it.
void GasSolver::Impl::find_row_patterns(int c) {
  Impl& m = *this;
  const std::size_t nr = m.mrows[c].size();
  const StencilMatrix& M = m.momentum[c];
  const int* outer = M.matrix().outerIndexPtr();
  constexpr std::uint32_t kNone = ~std::uint32_t(0);
  m.patterns[c].clear();
  m.pattern_of[c].assign(nr, kNone);
  m.run_length[c].assign(nr, 0);
  for (std::size_t r = 0; r < nr; ++r) {
    const MomentumRow& mr = m.mrows[c][r];
    RowPattern pat;
    pat.plain = m.interior[c][r] != 0;
    pat.length = outer[r + 1] - outer[r];
    pat.diag_pos = M.diagonal_slot(r) - outer[r];
    if (pat.length > 7 || pat.diag_pos < 0 || pat.diag_pos >= pat.length) continue;
    int written[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // per entry; [7]: a link outside the row
    ++written[pat.diag_pos];
    for (int l = 0; l < 6; ++l) {
      const detail::MomentumLink& lk = m.links[c][r][std::size_t(l)];
      pat.sign[l] = lk.sign;
      pat.wall_factor[l] = lk.wall_factor;
      if (lk.column == int(r)) {
        pat.kind[l] = RowPattern::fold;
      } else if (lk.column >= 0) {
        pat.kind[l] = RowPattern::entry;
        pat.pos[l] = M.link_slot(r, l) - outer[r];
        ++written[pat.pos[l] >= 0 && pat.pos[l] < pat.length ? pat.pos[l] : 7];
      } else {
        pat.kind[l] = RowPattern::fixed;
        pat.fixed_node[l] = std::ptrdiff_t(mr.fixed[std::size_t(l)]) - std::ptrdiff_t(mr.u);
      }
    }
    bool once = written[7] == 0;
    for (int q = 0; once && q < pat.length; ++q) once = written[q] == 1;
    if (!once) continue;
    for (int q = 0; q < pat.length; ++q)
      pat.entry_node[q] = std::ptrdiff_t(m.entry_node[c][std::size_t(outer[r] + q)]) - std::ptrdiff_t(mr.u);
    // The previous row's pattern is nearly always this one; otherwise look it up.
    auto same = [&](const RowPattern& o) {
      if (o.plain != pat.plain || o.length != pat.length || o.diag_pos != pat.diag_pos) return false;
      for (int l = 0; l < 6; ++l)
        if (o.kind[l] != pat.kind[l] || o.sign[l] != pat.sign[l] || o.wall_factor[l] != pat.wall_factor[l] ||
            (pat.kind[l] == RowPattern::entry && o.pos[l] != pat.pos[l]) ||
            (pat.kind[l] == RowPattern::fixed && o.fixed_node[l] != pat.fixed_node[l]))
          return false;
      for (int q = 0; q < pat.length; ++q)
        if (o.entry_node[q] != pat.entry_node[q]) return false;
      return true;
    };
    std::uint32_t id = kNone;
    if (r > 0 && m.pattern_of[c][r - 1] != kNone && same(m.patterns[c][m.pattern_of[c][r - 1]]))
      id = m.pattern_of[c][r - 1];
    for (std::size_t q = 0; id == kNone && q < m.patterns[c].size(); ++q)
      if (same(m.patterns[c][q])) id = std::uint32_t(q);
    if (id == kNone) {
      id = std::uint32_t(m.patterns[c].size());
      m.patterns[c].push_back(pat);
    }
    m.pattern_of[c][r] = id;
  }
  for (std::size_t r = nr; r-- > 0;) {
    if (m.pattern_of[c][r] == kNone) continue;
    const bool next = r + 1 < nr && m.pattern_of[c][r + 1] == m.pattern_of[c][r] &&
                      m.mrows[c][r + 1].u == m.mrows[c][r].u + 1 && m.mrows[c][r + 1].cell == m.mrows[c][r].cell + 1;
    m.run_length[c][r] = next ? m.run_length[c][r + 1] + 1 : 1;
  }
}

namespace {
// The cell layers of the neighbouring slabs in a rank's window (Impl::windows). A momentum row at
// node k reads the velocity at k +- 2 (the TVD scheme's far upwind node) and the face fluxes at
// k +- 1, which read the cells at k - 1 .. k + 1; a pressure row reads d and the velocity on its
// own faces. Three layers of current values cover that (tests/cli/mpi_gas_slabs.sh: the window
// one layer narrower changes the fields).
constexpr int kWindowLayers = 3;

// Threads of the row loops: the request (0: omp_get_max_threads()), at most one per 8192 cells.
int row_threads(int requested, std::size_t cells) {
  const int want = requested > 0 ? requested : std::max(1, omp_get_max_threads());
  const std::size_t most = std::max<std::size_t>(1, cells / 8192);
  return int(std::min<std::size_t>(std::size_t(want), most));
}

}  // namespace

std::array<std::ptrdiff_t, 3> strides(const GridField& f) {
  const std::ptrdiff_t sx = f.stride(0), sy = f.stride(1);
  return {1, sx, sx * sy};
}

GasSolver::GasSolver(GasConfig config)
    : config_(std::move(config)),
      grid_(config_.grid),
      layout_(grid_, config_.boundaries.x_walls, config_.boundaries.y_walls),
      impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.psi = config_.gas.compressibility();
  const double p0 = config_.boundaries.outlet_pressure;
  fields_.allocate(grid_, p0, m.psi * p0);
  exchange_.allocate(grid_);
  m.eps_old.allocate(grid_.cells(), 1, 1.0);
  m.rho_old.allocate(grid_.cells(), 1, m.psi * p0);
  m.p_old.allocate(grid_.cells(), 1, p0);
  m.div.allocate(grid_.cells(), 1, 0.0);
  m.p_corr.allocate(grid_.cells(), 1, 0.0);
  for (int c = 0; c < 3; ++c) {
    m.u_old[c].allocate(grid_.faces(c), 1, 0.0);
    m.flux[c].allocate(grid_.faces(c), 1, 0.0);
  }

  // Over ranks: this rank's box of cells in a grid of columns along x by rows along z (z_slabs:
  // one column, x_slabs: one row) and the rows it owns in each system (rank_slabs.hpp).
  const GasDecomposition dec = config_.solver.decomposition;
  m.split = dec != GasDecomposition::none;
  // A check of the read boxes: what a rank does not keep current is set to NaN at a step's end.
  if (const char* e = std::getenv("VIBROBED_GAS_POISON_STALE"); e != nullptr && std::string(e) == "1") m.poison_stale = true;
  const bool periodic_x = layout_.kind(0) == AxisKind::periodic;
  const int nranks = m.split && parallel::active() ? parallel::size() : 1;
  const int me = nranks > 1 ? parallel::rank() : 0;
  if (nranks > 1) m.ranks = GasRanks(parallel::comm(), me, nranks);
  // At most one box per cell along each axis: past them the other ranks hold no rows (they wait
  // for the gas's reductions and gathers, as for its whole step on every rank before).
  if (dec == GasDecomposition::boxes && config_.solver.rank_grid[0] > 0 && nranks > 1) {
    const std::array<int, 2> asked = config_.solver.rank_grid;
    if (asked[0] * asked[1] != nranks)
      throw ConfigError("the gas's rank_grid " + std::to_string(asked[0]) + " x " + std::to_string(asked[1]) + " needs " +
                        std::to_string(asked[0] * asked[1]) + " ranks; the run has " + std::to_string(nranks));
    if (asked[0] > grid_.n(0) || asked[1] > grid_.n(2))
      throw ConfigError("the gas's rank_grid cuts more boxes than there are cells along x or z");
  }
  const std::array<int, 2> shape = decomposition_grid(config_.solver, grid_.n(0), grid_.n(2), nranks, periodic_x);
  if (shape[0] > 1 && periodic_x)
    throw ConfigError("the gas's boxes cannot cut a periodic x axis (x_walls: periodic): use z_slabs");
  m.rank_grid = shape;
  const int nboxes = shape[0] * shape[1];
  constexpr int kUnbounded = NodeWindow::kUnbounded;
  // Rank r's nodes along x and z: [lo, hi) in cell layers (a lattice's last face to the last box
  // along the axis); its window kWindowLayers further on either side (unbounded at the grid's
  // ends). Rank r holds column r % columns of row r / columns.
  struct Span {
    int lo, hi;
  };
  struct Box {
    Span x{0, 0}, z{0, 0};
  };
  auto cut = [&](int n, int part, int parts, int widen) {
    const ZSlab sl = z_slab(n, part, parts);
    return Span{part == 0 ? -kUnbounded : sl.k0 - widen, part + 1 == parts ? kUnbounded : sl.k1 + widen};
  };
  std::vector<Box> owned_box(static_cast<std::size_t>(nranks)), window_box(static_cast<std::size_t>(nranks));
  for (int r = 0; r < nboxes; ++r) {
    const int bx = r % shape[0], bz = r / shape[0];
    owned_box[std::size_t(r)] = {cut(grid_.n(0), bx, shape[0], 0), cut(grid_.n(2), bz, shape[1], 0)};
    window_box[std::size_t(r)] = {cut(grid_.n(0), bx, shape[0], kWindowLayers),
                                  cut(grid_.n(2), bz, shape[1], kWindowLayers)};
  }
  for (const Box& o : owned_box)
    m.boxes.box.push_back({std::array<int, 2>{o.x.lo, o.x.hi}, std::array<int, 2>{-kUnbounded, kUnbounded},
                           std::array<int, 2>{o.z.lo, o.z.hi}});
  for (const Box& w : window_box)
    m.window_boxes.box.push_back({std::array<int, 2>{w.x.lo, w.x.hi}, std::array<int, 2>{-kUnbounded, kUnbounded},
                                  std::array<int, 2>{w.z.lo, w.z.hi}});

  // The row order: box by box (rank order), i fastest, then j, then k within each box, so that a
  // rank's rows are one block in every system (rank_slabs.hpp). With one column it is the plain
  // i, j, k order, whatever the rows along z.
  auto column_of = [&](int i) {  // the column of boxes along x holding a node
    int b = 0;
    while (b + 1 < shape[0] && i >= owned_box[std::size_t(b)].x.hi) ++b;
    return b;
  };
  auto in_box = [&](const Box& bx, int lo_x, int hi_x, int lo_z, int hi_z) {  // inclusive ranges cut to a box
    return std::array<int, 4>{std::max(lo_x, bx.x.lo), std::min(hi_x, bx.x.hi - 1), std::max(lo_z, bx.z.lo),
                              std::min(hi_z, bx.z.hi - 1)};
  };
  // Momentum systems: rows are the active face nodes.
  std::array<std::vector<int>, 3> row_at;  // lattice node (GridField index) -> row, or -1
  for (int c = 0; c < 3; ++c) {
    const std::size_t n = layout_.unknowns(c);
    m.rows[c].clear();
    m.rows[c].reserve(n);
    for (int b = 0; b < nboxes; ++b) {
      const auto e = in_box(owned_box[std::size_t(b)], layout_.active_lo(c, 0), layout_.active_hi(c, 0),
                            layout_.active_lo(c, 2), layout_.active_hi(c, 2));
      for (int k = e[2]; k <= e[3]; ++k)
        for (int j = layout_.active_lo(c, 1); j <= layout_.active_hi(c, 1); ++j)
          for (int i = e[0]; i <= e[1]; ++i) m.rows[c].push_back({i, j, k});
    }
    if (m.rows[c].size() != n) throw std::logic_error("gas: the row order misses active nodes");
    row_at[c].assign(fields_.velocity[c].values.size(), -1);
    for (std::size_t r = 0; r < n; ++r) {
      const auto& nd = m.rows[c][r];
      row_at[c][fields_.velocity[c].index(nd[0], nd[1], nd[2])] = int(r);
    }
    m.links[c].assign(n, {});
    std::vector<std::array<int, 6>> cols(n);
    for (std::size_t r = 0; r < n; ++r) {
      for (int l = 0; l < 6; ++l) {
        std::array<int, 3> node = m.rows[c][r];
        const int d = kLinkAxis[l];
        node[d] += kLinkSide[l];
        MomentumLink lk;
        if (node[d] < layout_.core_lo(c, d) || node[d] > layout_.core_hi(c, d)) {
          const NodeImage im = layout_.face_image(c, d, node[d]);
          node[d] = im.image;
          lk.sign = im.sign;
          lk.wall_factor = im.wall_factor;
        }
        lk.node = node;
        if (layout_.is_active(c, node[0], node[1], node[2]))
          lk.column = row_at[c][fields_.velocity[c].index(node[0], node[1], node[2])];
        m.links[c][r][l] = lk;
        cols[r][l] = lk.column;
      }
    }
    m.momentum[c].build(n, cols);
    // Rows whose six links are plain unknowns one step away (no wall, image or periodic wrap)
    // in the row's own column of boxes: their compressed row is, in column order, -z, -y, -x,
    // the diagonal, +x, +y, +z (within a box the rows run i fastest; the box below comes before
    // a box in the numbering and the one above after it, but a box beside it along x would put
    // its link out of that order).
    m.interior[c].assign(n, 0);
    const int* outer = m.momentum[c].matrix().outerIndexPtr();
    for (std::size_t r = 0; r < n; ++r) {
      const std::array<int, 3>& nd = m.rows[c][r];
      bool plain = outer[r + 1] - outer[r] == 7;
      for (int l = 0; l < 6; ++l) {
        const MomentumLink& lk = m.links[c][r][l];
        std::array<int, 3> next = nd;
        next[std::size_t(kLinkAxis[l])] += kLinkSide[l];
        plain = plain && lk.column >= 0 && lk.node == next && column_of(next[0]) == column_of(nd[0]) &&
                lk.sign == 1.0 && lk.wall_factor == 0.0;
      }
      m.interior[c][r] = plain ? 1 : 0;
    }
    m.a_diag[c].assign(n, 0.0);
    m.d_coef[c].assign(n, 0.0);
    m.residual[c].assign(n, 0.0);
    m.x[c] = Eigen::VectorXd::Zero(Eigen::Index(n));
  }

  std::size_t lattice_nodes = 0;
  for (int c = 0; c < 3; ++c) lattice_nodes = std::max(lattice_nodes, fields_.velocity[c].values.size());
  for (int d = 0; d < 3; ++d) {
    m.face_flux[d].assign(lattice_nodes, 0.0);
    m.face_dc[d].assign(lattice_nodes, 0.0);
  }

  // Pressure-correction system: one row per owned cell.
  const int nx = grid_.n(0), ny = grid_.n(1), nz = grid_.n(2);
  const std::size_t ncell = grid_.cells().owned_count();
  m.cells.reserve(ncell);
  for (int b = 0; b < nboxes; ++b) {
    const auto e = in_box(owned_box[std::size_t(b)], 0, nx - 1, 0, nz - 1);
    for (int k = e[2]; k <= e[3]; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = e[0]; i <= e[1]; ++i) m.cells.push_back({i, j, k});
  }
  std::vector<int> cell_at(std::size_t(nx) * std::size_t(ny) * std::size_t(nz), -1);
  for (std::size_t r = 0; r < m.cells.size(); ++r)
    cell_at[(std::size_t(m.cells[r][2]) * std::size_t(ny) + std::size_t(m.cells[r][1])) * std::size_t(nx) +
            std::size_t(m.cells[r][0])] = int(r);
  auto cell_row = [&](std::array<int, 3> n) {
    return cell_at[(std::size_t(n[2]) * std::size_t(ny) + std::size_t(n[1])) * std::size_t(nx) + std::size_t(n[0])];
  };
  m.plinks.assign(ncell, {});
  for (std::size_t r = 0; r < ncell; ++r) {
    for (int l = 0; l < 6; ++l) {
      const int d = kLinkAxis[l];
      const int N = grid_.n(d);
      std::array<int, 3> face = m.cells[r];
      if (kLinkSide[l] > 0) face[d] += 1;
      PressureLink pl;
      if (layout_.kind(d) == AxisKind::periodic) {
        face[d] = ((face[d] % N) + N) % N;
        std::array<int, 3> nb = m.cells[r];
        nb[d] = ((nb[d] + kLinkSide[l]) % N + N) % N;
        pl.kind = PressureLink::interior;
        pl.column = cell_row(nb);
      } else if (layout_.is_fixed(d, d, face[d]) || layout_.is_inlet(d, d, face[d])) {
        pl.kind = PressureLink::closed;
      } else if (d == 2 && face[d] == N) {
        pl.kind = PressureLink::outlet;
      } else {
        std::array<int, 3> nb = m.cells[r];
        nb[d] += kLinkSide[l];
        pl.kind = PressureLink::interior;
        pl.column = cell_row(nb);
      }
      pl.face = face;
      m.plinks[r][l] = pl;
    }
  }
  m.pressure.resize({nx, ny, nz}, {layout_.kind(0) == AxisKind::periodic,
                                   layout_.kind(1) == AxisKind::periodic, false});

  // Flat indices for the assembly loops.
  for (int c = 0; c < 3; ++c) {
    const GridField& u = fields_.velocity[c];
    m.mrows[c].resize(m.rows[c].size());
    for (std::size_t r = 0; r < m.rows[c].size(); ++r) {
      const auto& n = m.rows[c][r];
      MomentumRow& mr = m.mrows[c][r];
      mr.u = u.index(n[0], n[1], n[2]);
      mr.cell = fields_.pressure.index(n[0], n[1], n[2]);
      for (int d = 0; d < 3; ++d) mr.flux[d] = m.flux[d].index(n[0], n[1], n[2]);
      for (int l = 0; l < 6; ++l) {
        const auto& nd = m.links[c][r][l].node;
        mr.fixed[l] = u.index(nd[0], nd[1], nd[2]);
      }
    }
    // The node of every stored entry's column, for the residual of the rows that are not plain.
    const SparseMatrix& A = m.momentum[c].matrix();
    const int nnz = A.outerIndexPtr()[A.rows()];
    m.entry_node[c].resize(std::size_t(nnz));
    for (int q = 0; q < nnz; ++q) m.entry_node[c][std::size_t(q)] = m.mrows[c][std::size_t(A.innerIndexPtr()[q])].u;
    m.find_row_patterns(c);
  }
  m.rows_kernel = gas_row_kernels(config_.solver.simd);
  m.pcell.resize(ncell);
  m.pfaces.assign(ncell, {});
  m.pkind.assign(ncell, {});
  std::size_t largest = fields_.pressure.values.size();
  for (int d = 0; d < 3; ++d) largest = std::max({largest, m.flux[d].values.size(), layout_.unknowns(d)});
  if (largest > std::numeric_limits<std::uint32_t>::max())
    throw ConfigError("gas grid: too many nodes for the 32-bit indices of the pressure assembly");
  for (std::size_t r = 0; r < ncell; ++r) {
    const auto& n = m.cells[r];
    m.pcell[r] = fields_.pressure.index(n[0], n[1], n[2]);
    for (int l = 0; l < 6; ++l) {
      const PressureLink& pl = m.plinks[r][l];
      m.pkind[r][l] = static_cast<unsigned char>(pl.kind);
      if (pl.kind == PressureLink::closed) continue;
      const int d = kLinkAxis[l];
      const auto& fc = pl.face;
      PressureFace pf;
      pf.face = std::uint32_t(m.flux[d].index(fc[0], fc[1], fc[2]));
      pf.cell_r = std::uint32_t(fields_.pressure.index(fc[0], fc[1], fc[2]));
      int L[3] = {fc[0], fc[1], fc[2]};
      L[d] -= 1;
      pf.cell_l = std::uint32_t(fields_.pressure.index(L[0], L[1], L[2]));
      const int mrow = row_at[d][fields_.velocity[d].index(fc[0], fc[1], fc[2])];
      if (mrow < 0) throw std::logic_error("gas: a pressure face without a momentum row");
      pf.mrow = std::uint32_t(mrow);
      m.pfaces[r][l] = pf;
    }
  }
  m.pressure_run_length.assign(ncell, 0);
  for (std::size_t r = ncell; r-- > 0;) {
    bool next = r + 1 < ncell && m.pcell[r + 1] == m.pcell[r] + 1 && m.pkind[r + 1] == m.pkind[r] &&
                m.cells[r + 1][0] == m.cells[r][0] + 1 && m.cells[r + 1][1] == m.cells[r][1] &&
                m.cells[r + 1][2] == m.cells[r][2];
    for (int l = 0; next && l < 6; ++l) {
      if (m.pkind[r][l] == PressureLink::closed) continue;
      const PressureFace &a = m.pfaces[r][l], &b = m.pfaces[r + 1][l];
      next = b.face == a.face + 1 && b.cell_l == a.cell_l + 1 && b.cell_r == a.cell_r + 1 && b.mrow == a.mrow + 1;
    }
    m.pressure_run_length[r] = next ? m.pressure_run_length[r + 1] + 1 : 1;
  }
  m.pc.assign(ncell, 0.0);

  // Every rank's rows and window of a system whose row q sits at node[q] (ascending rows).
  auto split = [&](const std::vector<std::array<int, 3>>& nodes, std::vector<RowSet>& owned,
                   std::vector<RowSet>& windows) {
    owned.assign(std::size_t(nranks), {});
    windows.assign(std::size_t(nranks), {});
    auto inside = [](const Box& b, const std::array<int, 3>& n) {
      return n[0] >= b.x.lo && n[0] < b.x.hi && n[2] >= b.z.lo && n[2] < b.z.hi;
    };
    for (int r = 0; r < nboxes; ++r)
      for (std::size_t q = 0; q < nodes.size(); ++q) {
        if (inside(owned_box[std::size_t(r)], nodes[q])) owned[std::size_t(r)].add(q, q + 1);
        if (inside(window_box[std::size_t(r)], nodes[q])) windows[std::size_t(r)].add(q, q + 1);
      }
  };
  split(m.cells, m.cell_ranges, m.cell_windows);
  m.own_cells = m.cell_ranges[std::size_t(me)];
  m.win_cells = m.cell_windows[std::size_t(me)];
  if (nranks > 1) m.cell_exchange.build(m.cell_ranges, m.cell_windows, me);
  for (int c = 0; c < 3; ++c) {
    split(m.rows[c], m.ranges[c], m.windows[c]);
    m.own[c] = m.ranges[c][std::size_t(me)];
    m.win[c] = m.windows[c][std::size_t(me)];
    // The owned rows' first and last node along each axis (the face pass of the assembly reads
    // from them).
    for (int d = 0; d < 3; ++d) m.own_first[c][d] = kUnbounded, m.own_last[c][d] = -kUnbounded;
    m.own[c].for_each([&](std::size_t q) {
      for (int d = 0; d < 3; ++d) {
        m.own_first[c][d] = std::min(m.own_first[c][d], m.rows[c][q][std::size_t(d)]);
        m.own_last[c][d] = std::max(m.own_last[c][d], m.rows[c][q][std::size_t(d)]);
      }
    });
    if (nranks > 1) {
      m.halo[c].build(m.momentum[c].matrix(), m.ranges[c], me);
      m.window_exchange[c].build(m.ranges[c], m.windows[c], me);
    }
  }
  // The light stages (fluxes, divergence, corrections) run over the window only, and after each
  // solve the neighbours' rows of the window come from their owners (WindowExchange); the fields
  // are made whole on every rank once, at the end of the step (Step::finish).
  if (me < nboxes) {
    const Box& w = window_box[std::size_t(me)];
    m.window.lo = {w.x.lo, -kUnbounded, w.z.lo};
    m.window.hi = {w.x.hi, kUnbounded, w.z.hi};
    const Box& o = owned_box[std::size_t(me)];
    m.owned_nodes.lo = {o.x.lo, -kUnbounded, o.z.lo};
    m.owned_nodes.hi = {o.x.hi, kUnbounded, o.z.hi};
  } else {
    m.window.lo = {0, 0, 0}, m.window.hi = {0, 0, 0};  // past the boxes: no nodes
    m.owned_nodes = m.window;
  }

  m.threads = row_threads(config_.solver.threads, ncell);
  PressureSolverSettings ps = config_.solver.pressure_solver;
  ps.threads = m.threads;
  if (m.split) {
    if (ps.kind != PressureSolverKind::pfmg)
      throw ConfigError("the gas split over ranks solves the pressure with hypre's PFMG (solver.pressure_solver: pfmg)");
    ps.ranks = m.ranks;
    // The box's cells, one block of rows in box order (empty past the boxes).
    if (me < nboxes) {
      const auto e = in_box(owned_box[std::size_t(me)], 0, nx - 1, 0, nz - 1);
      ps.box_lo = {e[0], 0, e[2]};
      ps.box_hi = {e[1] + 1, ny, e[3] + 1};
      ps.box_first_row = m.own_cells.empty() ? 0 : m.own_cells.parts.front().begin;
    } else {
      ps.box_lo = {0, 0, 0}, ps.box_hi = {0, 0, 0};
    }
  }
  m.p_solver = make_pressure_solver(ps, m.pressure.dims, m.pressure.periodic);
  m.dt_next = config_.solver.dt_max;
  initialise(0.0);
}

GasSolver::~GasSolver() = default;

std::array<int, 2> decomposition_grid(const SolverSettings& s, int nx, int nz, int ranks, bool periodic_x) {
  switch (s.decomposition) {
    case GasDecomposition::none: return {1, 1};
    case GasDecomposition::z_slabs: return {1, std::min(ranks, nz)};
    case GasDecomposition::x_slabs: return {std::min(ranks, nx), 1};
    case GasDecomposition::boxes: break;
  }
  if (ranks <= 1) return {1, 1};
  if (s.rank_grid[0] > 0 && s.rank_grid[1] > 0) return s.rank_grid;
  return gas_rank_grid(nx, nz, ranks, !periodic_x);
}

const RankBoxes* GasSolver::rank_boxes() const { return impl_->ranks.distributed() ? &impl_->boxes : nullptr; }
const RankBoxes* GasSolver::rank_windows() const { return impl_->ranks.distributed() ? &impl_->window_boxes : nullptr; }

namespace {
// The rows [0, n) outside `keep` set to NaN (at(r): the value of row r), so that a read of what
// a rank does not keep current shows (VIBROBED_GAS_POISON_STALE, tests/cli/mpi_gas_slabs.sh).
template <class At>
void poison_outside(const RowSet& keep, std::size_t n, At&& at) {
  std::size_t next = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const RowRange& p : keep.parts) {
    for (std::size_t r = next; r < p.begin; ++r) *at(r) = nan;
    next = p.end;
  }
  for (std::size_t r = next; r < n; ++r) *at(r) = nan;
}
}  // namespace

void GasSolver::read_boxes(const void* reader, const std::vector<std::array<int, 4>>& boxes) {
  Impl& m = *impl_;
  if (!m.ranks.distributed()) return;
  const int P = m.ranks.size(), me = m.ranks.rank();
  if (!boxes.empty() && int(boxes.size()) != P) throw std::logic_error("gas read_boxes: one box per rank");
  // Each reader's boxes kept apart; a rank reads the smallest box holding all of its readers'.
  std::erase_if(m.readers, [&](const auto& e) { return e.first == reader; });
  if (!boxes.empty()) m.readers.emplace_back(reader, boxes);
  m.view_boxes.assign(m.readers.empty() ? 0 : std::size_t(P), std::array<int, 4>{0, 0, 0, 0});
  for (const auto& [who, b] : m.readers)
    for (int r = 0; r < P; ++r) {
      std::array<int, 4>& u = m.view_boxes[std::size_t(r)];
      const std::array<int, 4>& v = b[std::size_t(r)];
      if (v[0] >= v[1] || v[2] >= v[3]) continue;
      if (u[0] >= u[1] || u[2] >= u[3]) u = v;
      else u = {std::min(u[0], v[0]), std::max(u[1], v[1]), std::min(u[2], v[2]), std::max(u[3], v[3])};
    }
  const std::vector<std::array<int, 4>>& all = m.view_boxes;
  m.view = !m.readers.empty();
  if (!m.view) {
    make_whole();
    return;
  }
  // Rank r reads a node at n (its indices along x and z) if it lies in r's window or in its box
  // of cells (a lattice's nodes along its own axis: the faces of those cells, one more).
  auto reads = [&](int r, int lattice, const std::array<int, 3>& n) {
    const auto& w = m.window_boxes.box[std::size_t(r)];
    if (n[0] >= w[0][0] && n[0] < w[0][1] && n[2] >= w[2][0] && n[2] < w[2][1]) return true;
    const std::array<int, 4>& b = all[std::size_t(r)];
    const int x1 = b[1] + (lattice == 0 ? 1 : 0), z1 = b[3] + (lattice == 2 ? 1 : 0);
    return n[0] >= b[0] && n[0] < x1 && n[2] >= b[2] && n[2] < z1;
  };
  // One system: what this rank sends each rank (its rows the other reads), what it receives from
  // each (their rows it reads), and the rows then current on it.
  auto build = [&](const std::vector<std::array<int, 3>>& nodes, const std::vector<RowSet>& owned, int lattice,
                   WindowExchange& ex, RowSet& current) {
    std::vector<RowSet> send(static_cast<std::size_t>(P)), recv(static_cast<std::size_t>(P));
    for (int r = 0; r < P; ++r) {
      if (r == me) continue;
      owned[std::size_t(me)].for_each([&](std::size_t q) {
        if (reads(r, lattice, nodes[q])) send[std::size_t(r)].add(q, q + 1);
      });
      owned[std::size_t(r)].for_each([&](std::size_t q) {
        if (reads(me, lattice, nodes[q])) recv[std::size_t(r)].add(q, q + 1);
      });
    }
    ex.build_links(send, recv, me);
    current = owned[std::size_t(me)];
    for (const RowSet& r : recv) current = unite(current, r);
  };
  for (int c = 0; c < 3; ++c) build(m.rows[c], m.ranges[c], c, m.view_exchange[c], m.current[c]);
  build(m.cells, m.cell_ranges, -1, m.view_cell_exchange, m.current_cells);
  // The fields current in the new boxes now, from the owned rows of the fields as they are
  // (whole, they are current there already: the next step ends on the boxes).
  if (m.whole) return;
  gather_fields(false);
  refresh(m.t_fields);
}

HypreMomentumSolver& GasSolver::hypre_momentum(int c) {
  Impl& m = *impl_;
  if (m.hypre_momentum[std::size_t(c)]) return *m.hypre_momentum[std::size_t(c)];
  // The lattice's active nodes, this rank's box of them (one block of rows) and where each of its
  // rows' stencil entries sits in the compressed rows.
  HypreMomentumLattice lat;
  for (int d = 0; d < 3; ++d) {
    lat.lo[std::size_t(d)] = layout_.active_lo(c, d), lat.hi[std::size_t(d)] = layout_.active_hi(c, d);
    lat.periodic[std::size_t(d)] = layout_.kind(d) == AxisKind::periodic;
  }
  const RowSet& own = m.own[std::size_t(c)];
  if (own.parts.size() > 1) throw std::logic_error("gas: a rank's momentum rows are not one block");
  std::vector<std::array<int, 7>> slots;
  bool not_neighbour = false;
  if (!own.empty()) {
    lat.first_row = own.parts.front().begin;
    lat.box_lo = m.own_first[std::size_t(c)], lat.box_hi = m.own_last[std::size_t(c)];
    const StencilMatrix& M = m.momentum[std::size_t(c)];
    own.for_each([&](std::size_t r) {
      std::array<int, 7> e;
      e[0] = M.diagonal_slot(r);
      for (int l = 0; l < 6; ++l) {
        const MomentumLink& lk = m.links[std::size_t(c)][r][std::size_t(l)];
        int q = lk.column >= 0 && lk.column != int(r) ? M.link_slot(r, l) : -1;
        for (int o = 0; o < l && q >= 0; ++o)
          if (e[std::size_t(1 + o)] == q) q = -1;  // the entry already given to an earlier link
        if (q >= 0) {
          // hypre links a node to its neighbour one step along the link's axis (across a
          // periodic end): the link's node must be that one.
          const int d = kLinkAxis[l];
          const int period = lat.hi[std::size_t(d)] - lat.lo[std::size_t(d)] + 1;
          int want = m.rows[std::size_t(c)][r][std::size_t(d)] + kLinkSide[l];
          if (lat.periodic[std::size_t(d)]) want = lat.lo[std::size_t(d)] + ((want - lat.lo[std::size_t(d)]) % period + period) % period;
          if (lk.node[std::size_t(d)] != want) not_neighbour = true;
        }
        e[std::size_t(1 + l)] = q;
      }
      slots.push_back(e);
    });
  }
  // Every rank stops alike (its own rows decide; the first solve is reached by all at once).
  if (m.ranks.max(not_neighbour ? 1.0 : 0.0) > 0.0)
    throw RunError("gas: solver.momentum_solver: hypre_bicgstab needs every momentum link to a neighbouring node; this "
                   "grid's walls give other links (use jacobi_bicgstab)");
  m.hypre_momentum[std::size_t(c)] = std::make_unique<HypreMomentumSolver>(lat, std::move(slots), m.ranks);
  return *m.hypre_momentum[std::size_t(c)];
}

void GasSolver::set_whole_at_end(bool whole) { impl_->whole_at_end = whole; }
std::array<std::int64_t, 2> GasSolver::step_ends() const { return {impl_->ends_whole, impl_->ends_view}; }

void GasSolver::make_whole() {
  Impl& m = *impl_;
  if (!m.ranks.distributed() || m.whole) return;
  gather_fields(true);
  refresh(m.t_fields);
  // The step that made these fields took its void fraction as the next one's previous one
  // (Step::finish), where it was current: whole now, it is whole there too.
  m.eps_old.values = fields_.void_fraction.values;
}

// The velocities, the pressure and the void fraction from the rows each rank owns, as they are
// in the fields, onto every rank (whole: the coupling, the probes and the checkpoints read the
// whole gas) or onto each rank's window and read box (read_boxes). The velocities go through the
// momentum unknowns x (at a step's end its converged assembly left there the owned rows'
// velocities, the same values), so x is whole too where the fields are; the cell fields through
// p' 's work vector, which the next solve clears.
void GasSolver::gather_fields(bool whole) {
  Impl& m = *impl_;
  auto move = [&](double* field, double* v, std::size_t n, const RowSet& own, const std::vector<RowSet>& ranges,
                  const WindowExchange& view, const RowSet& current, auto&& at) {
    own.for_each([&](std::size_t r) { v[r] = field[at(r)]; });
    if (whole) {
      m.ranks.gather_rows(v, ranges);
      for (std::size_t r = 0; r < n; ++r) field[at(r)] = v[r];
      return;
    }
    view.exchange(v, m.ranks);
    if (m.poison_stale) poison_outside(current, n, [&](std::size_t r) { return &field[at(r)]; });
    current.for_each([&](std::size_t r) { field[at(r)] = v[r]; });
  };
  for (int c = 0; c < 3; ++c) {
    const auto& rows = m.mrows[c];
    move(fields_.velocity[c].values.data(), m.x[c].data(), rows.size(), m.own[c], m.ranges[c], m.view_exchange[c],
         m.current[c], [&](std::size_t r) { return rows[r].u; });
  }
  for (GridField* f : {&fields_.pressure, &fields_.void_fraction})
    move(f->values.data(), m.pc.data(), m.pc.size(), m.own_cells, m.cell_ranges, m.view_cell_exchange,
         m.current_cells, [&](std::size_t r) { return std::size_t(m.pcell[r]); });
  m.whole = whole;
}

void GasSolver::commit_void_fraction_history() {
  fill_cell_halo(layout_, fields_.void_fraction, CellHalo::zero_gradient, 0.0);
  impl_->eps_old = fields_.void_fraction;
}

void GasSolver::initialise(double t0) {
  Impl& m = *impl_;
  m.whole = true;  // every rank computes the same whole fields
  m.t_fields = t0;
  const Eigen::Vector3d g = config_.gravity ? config_.gravity(t0) : Eigen::Vector3d(0, 0, -9.81);
  const BoundaryValues bv = evaluate_boundaries(config_.boundaries, t0);
  const double pout = bv.outlet_pressure;
  const double h = grid_.h(2);
  const double a = m.psi * g.z() * h / 2.0;
  fill_cell_halo(layout_, fields_.void_fraction, CellHalo::zero_gradient, 0.0);
  for (int j = 0; j < grid_.n(1); ++j)
    for (int i = 0; i < grid_.n(0); ++i) {
      // Discrete hydrostatics of the momentum equation below: at the outlet face
      // 2 (p_out - p) = rho(p_out) g_z h, inside p_L (1 + a) = p_R (1 - a).
      double p = pout - m.psi * pout * g.z() * h / 2.0;
      for (int k = grid_.n(2) - 1; k >= 0; --k) {
        fields_.pressure(i, j, k) = p;
        p = p * (1.0 - a) / (1.0 + a);
      }
    }
  for (std::size_t q = 0; q < fields_.pressure.values.size(); ++q)
    fields_.density.values[q] = m.psi * fields_.pressure.values[q];
  for (int c = 0; c < 3; ++c)
    std::fill(fields_.velocity[c].values.begin(), fields_.velocity[c].values.end(), 0.0);
  for (const auto& n : m.rows[2]) {
    const double ef = 0.5 * (fields_.void_fraction(n[0], n[1], n[2] - 1) +
                             fields_.void_fraction(n[0], n[1], std::min(n[2], grid_.n(2) - 1)));
    fields_.velocity[2](n[0], n[1], n[2]) = bv.inlet_superficial_velocity / ef;
  }
  refresh(t0);
  commit_void_fraction_history();
}

void GasSolver::refresh(double t) {
  Impl& m = *impl_;
  const BoundaryValues bv = evaluate_boundaries(config_.boundaries, t);
  fill_cell_halo(layout_, fields_.void_fraction, CellHalo::zero_gradient, 0.0);
  fill_cell_halo(layout_, fields_.pressure, CellHalo::pressure, bv.outlet_pressure);
  for (std::size_t q = 0; q < fields_.pressure.values.size(); ++q)
    fields_.density.values[q] = m.psi * fields_.pressure.values[q];
  for (int c = 0; c < 3; ++c) {
    fill_velocity_halo(layout_, c, fields_.velocity[c], bv, fields_.void_fraction);
    GridField& gp = fields_.pressure_gradient[c];
    const double inv_h = 1.0 / grid_.h(c);
    for (const auto& n : m.rows[c]) {
      std::array<int, 3> l = n;
      l[c] -= 1;
      gp(n[0], n[1], n[2]) =
          (fields_.pressure(n[0], n[1], n[2]) - fields_.pressure(l[0], l[1], l[2])) * inv_h;
    }
    fill_gradient_halo(layout_, c, gp);
  }
}

double GasSolver::gas_mass() const {
  double s = 0.0;
  for (int k = 0; k < grid_.n(2); ++k)
    for (int j = 0; j < grid_.n(1); ++j)
      for (int i = 0; i < grid_.n(0); ++i)
        s += fields_.void_fraction(i, j, k) * fields_.density(i, j, k);
  return s * grid_.cell_volume();
}

double GasSolver::inlet_mass_flow() const {
  double s = 0.0;
  const double a = grid_.face_area(2);
  for (int j = 0; j < grid_.n(1); ++j)
    for (int i = 0; i < grid_.n(0); ++i)
      s += fields_.void_fraction(i, j, 0) * fields_.density(i, j, 0) *
           fields_.velocity[2](i, j, 0) * a;
  return s;
}

double GasSolver::outlet_mass_flow() const {
  double s = 0.0;
  const int N = grid_.n(2);
  const double a = grid_.face_area(2);
  for (int j = 0; j < grid_.n(1); ++j)
    for (int i = 0; i < grid_.n(0); ++i) {
      const double ef = 0.5 * (fields_.void_fraction(i, j, N - 1) + fields_.void_fraction(i, j, N));
      const double rf = 0.5 * (fields_.density(i, j, N - 1) + fields_.density(i, j, N));
      s += ef * rf * fields_.velocity[2](i, j, N) * a;
    }
  return s;
}

StepReport GasSolver::step(double t, double dt) {
  StepReport r = try_step(t, dt);
  if (!r.converged) {
    char buf[480];
    std::snprintf(buf, sizeof buf,
                  "gas step from t = %.9g s (dt = %.3g s) did not converge in %d iterations: "
                  "mass residual %.3e (tolerance %.1e), momentum residual %.3e (tolerance %.1e); "
                  "allow smaller steps (solver.dt_min) or more iterations (solver.max_iterations)",
                  t, dt, r.iterations, r.mass_residual, config_.solver.mass_tolerance,
                  r.momentum_residual, config_.solver.momentum_tolerance);
    throw RunError(buf);
  }
  return r;
}

AdvanceReport GasSolver::advance(double t0, double t1) {
  check_inputs(t0);
  Impl& m = *impl_;
  const SolverSettings& s = config_.solver;
  AdvanceReport a;
  double t = t0;
  double dt = std::clamp(m.dt_next, s.dt_min, s.dt_max);
  const double span = t1 - t0;
  while (t1 - t > 1e-12 * std::max(1.0, std::fabs(span))) {
    double h = std::min(dt, t1 - t);
    // Avoid a sliver step at the end: split the remainder evenly instead.
    if (t1 - t - h > 0.0 && t1 - t - h < 0.25 * h) h = 0.5 * (t1 - t);
    StepReport r = try_step(t, h);
    a.timings.assemble_s += r.timings.assemble_s;
    a.timings.solve_s += r.timings.solve_s;
    a.timings.pressure_solve_s += r.timings.pressure_solve_s;
    a.timings.other_s += r.timings.other_s;
    a.timings.whole_s += r.timings.whole_s;
    a.iterations += r.iterations;
    a.pressure_iterations += r.pressure_iterations;
    a.pressure_solves += r.pressure_solves;
    if (!r.converged) {
      ++a.rejected;
      if (h <= s.dt_min * (1.0 + 1e-9)) step(t, h);  // throws with the diagnosis
      dt = std::max(0.5 * h, s.dt_min);
      continue;
    }
    t = (t1 - t - h) <= 1e-12 * std::max(1.0, std::fabs(span)) ? t1 : t + h;
    ++a.steps;
    a.dt_last = h;
    if (r.iterations <= std::max(2, s.max_iterations / 4)) dt = std::min(1.5 * dt, s.dt_max);
  }
  m.dt_next = dt;
  return a;
}

namespace {

// f(r) for r in [0, n), rows shared among nt threads in contiguous static blocks.
template <class F>
void for_rows(int nt, std::size_t n, F&& f) {
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t r = 0; r < std::ptrdiff_t(n); ++r) f(std::size_t(r));
}

// f(r) for the rows r of a set: one range (the whole system, a z-slab) split among the threads as
// for_rows, the short ranges of an x-slab (one per lattice line) shared out whole. The loops call
// f directly (no wrapping lambda), so that it is inlined into them as into for_rows's.
template <class F>
void for_set(int nt, const RowSet& set, F&& f) {
  if (set.parts.size() == 1) {
    const std::size_t b = set.parts[0].begin, n = set.parts[0].size();
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
    for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(n); ++q) f(b + std::size_t(q));
    return;
  }
  const RowRange* parts = set.parts.data();
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t p = 0; p < std::ptrdiff_t(set.parts.size()); ++p)
    for (std::size_t r = parts[p].begin; r < parts[p].end; ++r) f(r);
}
// f(b, e, slot) for blocks [b, e) that cover the set's rows: one range (the whole system, a
// z-slab) split into one block per thread of the team, the short ranges of an x-slab (one per
// lattice line) shared out whole. Each block has its own slot, below block_slots(nt, set).
inline std::size_t block_slots(int nt, const RowSet& set) {
  return set.parts.size() == 1 ? std::size_t(std::max(nt, 1)) : set.parts.size();
}
template <class F>
void for_blocks(int nt, const RowSet& set, F&& f) {
  if (set.parts.size() == 1) {
    const std::size_t b = set.parts[0].begin, n = set.parts[0].size();
    if (nt <= 1) return f(b, b + n, std::size_t(0));
#pragma omp parallel num_threads(nt)
    {
      // The team may be smaller than asked for (OMP_DYNAMIC, thread limits): split by its size.
      const std::size_t t = std::size_t(omp_get_thread_num()), m = std::size_t(omp_get_num_threads());
      f(b + n * t / m, b + n * (t + 1) / m, t);
    }
    return;
  }
  const RowRange* parts = set.parts.data();
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(set.parts.size()); ++q)
    f(parts[q].begin, parts[q].end, std::size_t(q));
}

// max(0, f(b, e) over the blocks of for_blocks). A maximum does not depend on the order, so
// neither does the result on the split.
template <class F>
double max_over_blocks(int nt, const RowSet& set, F&& f) {
  if (set.parts.size() == 1 && nt <= 1) return std::max(0.0, f(set.parts[0].begin, set.parts[0].end));
  std::vector<double> part(block_slots(nt, set), 0.0);
  for_blocks(nt, set, [&](std::size_t b, std::size_t e, std::size_t slot) { part[slot] = f(b, e); });
  double v = 0.0;
  for (double q : part) v = std::max(v, q);
  return v;
}
// max(0, f(r) over the set's rows) by std::max (a NaN f(r) is passed over), as max_over_blocks.
template <class F>
double max_over_set(int nt, const RowSet& set, F&& f) {
  return max_over_blocks(nt, set, [&](std::size_t b, std::size_t e) __attribute__((always_inline)) {
    double v = 0.0;
    for (std::size_t r = b; r < e; ++r) v = std::max(v, f(r));
    return v;
  });
}

}  // namespace

// Threads of the light, memory-bound row loops (fluxes, divergence, corrections, copies): one.
// They gain little from a second thread, and each parallel region can wait for a descheduled
// thread on a loaded machine; the assembly loops (most of the arithmetic) use the step's threads.
constexpr int kLightThreads = 1;

void mass_fluxes(const StaggeredGrid& grid, const GasFields& f, std::array<GridField, 3>& flux, const NodeWindow& window) {
  const double* eps = f.void_fraction.values.data();
  const double* rho = f.density.values.data();
  const GridField& p = f.pressure;
  const std::array<std::ptrdiff_t, 3> cs = strides(p);
  for (int c = 0; c < 3; ++c) {
    double* F = flux[c].values.data();
    const double* u = f.velocity[c].values.data();
    const double A = grid.face_area(c);
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = -1;
      hi[d] = grid.n(d) + (d == c ? 1 : 0);
    }
    window.clip(lo, hi);
    if (hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]) continue;
    const int nj = hi[1] - lo[1] + 1, nk = hi[2] - lo[2] + 1;
    const GridField& fl = flux[c];
    const std::size_t csc = std::size_t(cs[c]);
    for_rows(kLightThreads, std::size_t(nj) * std::size_t(nk), [&](std::size_t line) {
      const int j = lo[1] + int(line % std::size_t(nj)), k = lo[2] + int(line / std::size_t(nj));
      std::size_t q = fl.index(lo[0], j, k);
      const std::size_t cr = p.index(lo[0], j, k);
      const std::size_t cl = cr - csc;
      for (int i = 0; i <= hi[0] - lo[0]; ++i, ++q)
        F[q] = fv::mass_flux(eps[cl + std::size_t(i)], eps[cr + std::size_t(i)], rho[cl + std::size_t(i)],
                             rho[cr + std::size_t(i)], u[q], A);
    });
  }
}

// The stages of one implicit step from t to t + dt on the solver's fields (see gas_solver.hpp).
class GasSolver::Step {
 public:
  Step(GasSolver& s, double t, double dt, StepReport& rep)
      : s_(s), m_(*s.impl_), f_(s.fields_), st_(s.config_.solver), grid_(s.grid_), rep_(rep),
        t_(t), t1_(t + dt), inv_dt_(1.0 / dt), V_(grid_.cell_volume()), mu_(s.config_.gas.viscosity),
        psi_(m_.psi), nt_(m_.threads) {
    g_ = s.config_.gravity ? s.config_.gravity(t1_) : Eigen::Vector3d(0, 0, -9.81);
    bv_ = evaluate_boundaries(s.config_.boundaries, t1_);
    pout_ = bv_.outlet_pressure;
    uwall_ = bv_.wall_velocity_z;
    cs_ = strides(f_.pressure);
    for (int c = 0; c < 3; ++c) fs_[c] = strides(f_.velocity[c]);
    for (int d = 0; d < 3; ++d) dcoef_[d] = mu_ * grid_.face_area(d) / grid_.h(d);
  }

  const BoundaryValues& boundary_values() const { return bv_; }
  double reference_density() const { return psi_ * pout_; }

  // The state at the start of the step (for the time derivative and for a restore), then the
  // boundary values of the new time (the inlet velocity depends on the new void fraction).
  void start() {
    m_.p_solver->next_step();
    const BoundaryLayout& lay = s_.layout_;
    fill_cell_halo(lay, f_.void_fraction, CellHalo::zero_gradient, 0.0, m_.window);
    m_.rho_old.values = f_.density.values;
    m_.p_old.values = f_.pressure.values;
    for (int c = 0; c < 3; ++c) m_.u_old[c].values = f_.velocity[c].values;
    for (int c = 0; c < 3; ++c) fill_velocity_halo(lay, c, f_.velocity[c], bv_, f_.void_fraction, m_.window);
    fill_cell_halo(lay, f_.pressure, CellHalo::pressure, pout_, m_.window);
    update_density();
  }
  void restore() {
    f_.density.values = m_.rho_old.values;
    f_.pressure.values = m_.p_old.values;
    for (int c = 0; c < 3; ++c) f_.velocity[c].values = m_.u_old[c].values;
    s_.refresh(t_);
  }

  // Mass flow through the faces of the three lattices that the assembly reads (mass_fluxes),
  // over this rank's window.
  void fluxes() { mass_fluxes(grid_, f_, m_.flux, m_.window); }

  // div u of the owned cells (for the explicit viscous term), zero-gradient halo.
  void divergence() {
    const double* ux = f_.velocity[0].values.data();
    const double* uy = f_.velocity[1].values.data();
    const double* uz = f_.velocity[2].values.data();
    const double ih[3] = {1.0 / grid_.h(0), 1.0 / grid_.h(1), 1.0 / grid_.h(2)};
    const std::size_t sy = std::size_t(fs_[1][1]), sz = std::size_t(fs_[2][2]);
    for_set(kLightThreads, m_.win_cells, [&](std::size_t r) {
      const auto& n = m_.cells[r];
      const std::size_t a = f_.velocity[0].index(n[0], n[1], n[2]),
                        b = f_.velocity[1].index(n[0], n[1], n[2]),
                        c = f_.velocity[2].index(n[0], n[1], n[2]);
      m_.div.values[m_.pcell[r]] =
          (ux[a + 1] - ux[a]) * ih[0] + (uy[b + sy] - uy[b]) * ih[1] + (uz[c + sz] - uz[c]) * ih[2];
    });
    fill_cell_halo(s_.layout_, m_.div, CellHalo::zero_gradient, 0.0, m_.window);
  }

  double max_abs_velocity() const {
    double v = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double* u = f_.velocity[c].values.data();
      const MomentumRow* rows = m_.mrows[c].data();
      v = std::max(v, max_over_set(kLightThreads, m_.own[c], [&](std::size_t r) { return std::fabs(u[rows[r].u]); }));
    }
    return m_.ranks.max(v);
  }

  // The momentum system of lattice c at the current iterate (matrix, right-hand side, a_P, the
  // iterate as the solver's guess); returns max |b - A u| / (a_P u_ref) over its rows.
  double assemble_momentum(int c, double u_ref) {
    switch (c) {
      case 0:
        return assemble_momentum_lattice<0>(u_ref);
      case 1:
        return assemble_momentum_lattice<1>(u_ref);
      default:
        return assemble_momentum_lattice<2>(u_ref);
    }
  }
  // The lattice and the scheme as template arguments: the link loop unrolls with every axis
  // test decided at compile time (the arithmetic, and so the result, is the same).
  template <int C>
  double assemble_momentum_lattice(double u_ref) {
    switch (st_.convection) {
      case ConvectionScheme::upwind:
        return assemble_momentum_rows<ConvectionScheme::upwind, C>(u_ref);
      case ConvectionScheme::van_leer:
        return assemble_momentum_rows<ConvectionScheme::van_leer, C>(u_ref);
      case ConvectionScheme::smart:
        return assemble_momentum_rows<ConvectionScheme::smart, C>(u_ref);
      case ConvectionScheme::minmod:
        return assemble_momentum_rows<ConvectionScheme::minmod, C>(u_ref);
    }
    return 0.0;
  }

  template <ConvectionScheme Scheme, int c>
  double assemble_momentum_rows(double u_ref) {
    StencilMatrix& M = m_.momentum[c];
    const double* eps = f_.void_fraction.values.data();
    const double* rho = f_.density.values.data();
    const double* eps0 = m_.eps_old.values.data();
    const double* rho0 = m_.rho_old.values.data();
    const double* p = f_.pressure.values.data();
    const double* dv = m_.div.values.data();
    const double* u = f_.velocity[c].values.data();
    const double* u0 = m_.u_old[c].values.data();
    const double* K = s_.exchange_.coefficient[c].values.data();
    const double* S = s_.exchange_.source[c].values.data();
    const double Ac = grid_.face_area(c);
    const std::ptrdiff_t csc = cs_[c];
    double* b = M.rhs().data();
    double* x = m_.x[c].data();
    const MomentumRow* rows = m_.mrows[c].data();
    const auto* links = m_.links[c].data();
    const unsigned char* interior = m_.interior[c].data();
    double* a_diag = m_.a_diag[c].data();
    const double gc = g_[c];
    const double V = V_, inv_dt = inv_dt_, mu = mu_, uwall = uwall_;
    const double dcoef[3] = {dcoef_[0], dcoef_[1], dcoef_[2]};
    SparseMatrix& A = M.matrix_values();
    const int* outer = A.outerIndexPtr();
    const std::size_t* entry_node = m_.entry_node[c].data();
    double* val = A.valuePtr();
    // Node offsets of the six neighbours on lattice c.
    std::ptrdiff_t nb[6];
    for (int l = 0; l < 6; ++l) nb[l] = kLinkSide[l] * fs_[c][kLinkAxis[l]];
    // The compressed-row position of each link of an interior row (-z, -y, -x, diagonal, +x,
    // +y, +z).
    constexpr int kPos[6] = {2, 4, 1, 5, 0, 6};
    // This rank's rows (all of them without a decomposition); the residual is the largest over ranks.
    const RowSet& own = m_.own[c];
    if (own.empty()) return m_.ranks.max(0.0);
    high_faces<Scheme, c>();
    const double* const Fh[3] = {m_.face_flux[0].data(), m_.face_flux[1].data(), m_.face_flux[2].data()};
    const double* const Dh[3] = {m_.face_dc[0].data(), m_.face_dc[1].data(), m_.face_dc[2].data()};
    double* const dcoef_out = d_in_assembly() ? m_.d_coef[c].data() : nullptr;
    double* const res_out = m_.residual[c].data();
    auto row_residual = [&](std::size_t r) __attribute__((always_inline)) {
      const MomentumRow& mr = rows[r];
      const std::size_t R = mr.cell, L = mr.cell - std::size_t(csc);
      const double eps_f = fv::face_mean(eps[L], eps[R]);
      const double rho_f = fv::face_mean(rho[L], rho[R]);
      const double a0 = fv::momentum_time_coefficient(eps0[L] * rho0[L], eps0[R] * rho0[R], V, inv_dt);
      double ap = a0 + K[mr.u] * V;
      double rhs = a0 * u0[mr.u] + S[mr.u] * V;
      rhs = fv::momentum_explicit_source(rhs, eps_f, rho_f, Ac, V, p[L], p[R], gc, mu, dv[L], dv[R]);
      const bool plain = interior[r] != 0;
      double* row = val + outer[r];
      if (!plain) std::fill(row, val + outer[r + 1], 0.0);
      double anb[6];
      double diag_fold = 0.0;
      const std::ptrdiff_t n0 = std::ptrdiff_t(mr.u);
#pragma GCC unroll 6
      for (int l = 0; l < 6; ++l) {
        const int d = kLinkAxis[l];
        const int side = kLinkSide[l];
        // The high face of this node along d, or the low one (the high face of the node below,
        // seen from the other side: the flow and its correction change sign).
        const std::size_t fnode = side > 0 ? mr.u : std::size_t(n0 + nb[l]);
        const double Fout = side > 0 ? Fh[d][fnode] : -Fh[d][fnode];
        anb[l] = fv::momentum_link(dcoef[d], Fout);
        ap += anb[l];
        if (plain) {
          row[kPos[l]] = -anb[l];
        } else {
          const MomentumLink& lk = links[r][l];
          if (lk.column == int(r)) {
            diag_fold += lk.sign * anb[l];
            rhs += anb[l] * lk.wall_factor * uwall;
          } else if (lk.column >= 0) {
            M.add_link(r, l, -lk.sign * anb[l]);
            rhs += anb[l] * lk.wall_factor * uwall;
          } else {
            rhs += anb[l] * (lk.sign * u[mr.fixed[l]] + lk.wall_factor * uwall);
          }
        }
        // Deferred correction towards the limited higher-order face value (high_faces). A face
        // without flow adds nothing; -0.0 leaves every sum as it is, +0.0 would turn a -0.0 sum
        // into +0.0.
        if (Scheme != ConvectionScheme::upwind) {
          const double dc = side > 0 ? Dh[d][fnode] : -Dh[d][fnode];
          rhs += Fout != 0.0 ? dc : -0.0;
        }
      }
      ap -= diag_fold;
      b[r] = rhs;
      a_diag[r] = ap;
      x[r] = u[mr.u];
      // Residual of the current iterate, in column order (as a compressed-row product would).
      double ax = 0.0;
      if (plain) {
        row[3] = ap;
        const double* un = u + mr.u;
        ax += row[0] * un[nb[4]];
        ax += row[1] * un[nb[2]];
        ax += row[2] * un[nb[0]];
        ax += row[3] * un[0];
        ax += row[4] * un[nb[1]];
        ax += row[5] * un[nb[3]];
        ax += row[6] * un[nb[5]];
      } else {
        M.add_diagonal(r, ap);
        for (int q = outer[r]; q < outer[r + 1]; ++q) ax += val[q] * u[entry_node[q]];
      }
      if (dcoef_out != nullptr) {  // SIMPLEC's d of this row (predict_velocity otherwise)
        double rowsum = 0.0;
        for (int q = outer[r]; q < outer[r + 1]; ++q) rowsum += val[q];
        dcoef_out[r] = fv::velocity_correction_coefficient(eps_f, Ac, rowsum);
      }
      const double residual = rhs - ax;
      res_out[r] = residual;
      return std::fabs(residual) / (ap * u_ref);
    };
    const GasRowKernels kernel = m_.rows_kernel;
    // Runs of rows W at a time (bitwise row_residual's numbers), the rest row by row (every row
    // without a SIMD kernel).
    MomentumRowFields pr;
    pr.eps = eps, pr.rho = rho, pr.eps0 = eps0, pr.rho0 = rho0, pr.p = p, pr.div = dv;
    pr.u = u, pr.u0 = u0, pr.K = K, pr.S = S;
    for (int d = 0; d < 3; ++d) pr.face_flux[d] = Fh[d], pr.face_dc[d] = Dh[d], pr.diffusion[d] = dcoef[d];
    pr.deferred = Scheme != ConvectionScheme::upwind;
    pr.b = b, pr.x = x, pr.a_diag = a_diag, pr.val = val, pr.outer = outer;
    pr.cell_stride = csc;
    for (int l = 0; l < 6; ++l) pr.neighbour[l] = nb[l];
    pr.area = Ac, pr.gravity = gc, pr.volume = V, pr.inv_dt = inv_dt, pr.viscosity = mu, pr.u_ref = u_ref;
    pr.wall_velocity = uwall;
    pr.d_coef = dcoef_out;
    pr.residual = res_out;
    const std::uint32_t* run = m_.run_length[c].data();
    const std::uint32_t* pattern_of = m_.pattern_of[c].data();
    const RowPattern* pats = m_.patterns[c].data();
    const std::size_t W = std::size_t(kernel.width);
    const bool runs = kernel.run != nullptr;
    return m_.ranks.max(max_over_blocks(nt_, own, [&](std::size_t r, std::size_t e) {
      double v = 0.0;
      while (r < e) {
        const std::size_t len = runs ? std::min<std::size_t>(run[r], e - r) : 0;
        if (len > 0) {
          const std::size_t n = len / W * W;
          const RunKernel k = n > 0 ? kernel.run : kernel.run_one;
          const std::size_t m = n > 0 ? n : len;
          const double w = k(pr, pats[pattern_of[r]], r, m, rows[r].u, rows[r].cell);
          v = std::max(v, w);
          r += m;
        } else {
          v = std::max(v, row_residual(r));
          ++r;
        }
      }
      return v;
    }));
  }

  // The outward mass flow through the high face along d of every momentum control volume of
  // lattice c that a row of `own` reads (its own high faces and, as the low faces of the rows
  // above, those of the nodes one below the rows along d), and the face's deferred correction
  // (fv::high_face_correction). Both rows of a face read the one value, with its sign turned
  // for the row above: the same numbers the rows computed each for itself, at half the cost.
  template <ConvectionScheme Scheme, int c>
  void high_faces() {
    const double* u = f_.velocity[c].values.data();
    const double* const F[3] = {m_.flux[0].values.data(), m_.flux[1].values.data(), m_.flux[2].values.data()};
    const GridField& lat = f_.velocity[c];
    // The owned rows' nodes along each axis (a rank owns a box of them).
    const std::array<int, 3>& first = m_.own_first[c];
    const std::array<int, 3>& last = m_.own_last[c];
    const SmartFacesKernel faces = m_.rows_kernel.smart_faces;
    for (int d = 0; d < 3; ++d) {
      double* Fh = m_.face_flux[d].data();
      double* Dh = m_.face_dc[d].data();
      int lo[3], hi[3];
      for (int e = 0; e < 3; ++e) {
        lo[e] = first[std::size_t(e)] - (e == d ? 1 : 0);
        hi[e] = last[std::size_t(e)];
      }
      const std::ptrdiff_t sd = fs_[c][d];
      const int nj = hi[1] - lo[1] + 1, nk = hi[2] - lo[2] + 1;
      // The two flux-lattice values that straddle the high face along d (outward_flux): along
      // c, the fluxes of lattice c at the node and the next one; across it, the fluxes of
      // lattice d at the node's high d-face on both sides along c.
      const double* Fd = F[d];
      const std::ptrdiff_t fa = d == c ? 0 : fs_[d][d], fb = d == c ? fs_[c][c] : fs_[d][d] - fs_[d][c];
      const GridField& fl = m_.flux[d];
      // The step's threads, as the assembly loops: the limiter is most of the arithmetic here,
      // and each face is written by one line alone (the same values for any thread count).
      for_rows(nt_, std::size_t(nj) * std::size_t(nk), [&](std::size_t line) {
        const int j = lo[1] + int(line % std::size_t(nj)), k = lo[2] + int(line / std::size_t(nj));
        const std::size_t n = lat.index(lo[0], j, k);
        const std::size_t qf = fl.index(lo[0], j, k);
        int i = 0;
        if constexpr (Scheme == ConvectionScheme::smart) {
          if (faces != nullptr)  // W at a time (row_kernels.hpp), bitwise the loops below
            i = faces(hi[0] - lo[0] + 1, Fd + qf, fa, fb, u + n, sd, Fh + n, Dh + n);
        }
#if defined(__SSE2__) && defined(__x86_64__)
        if constexpr (Scheme == ConvectionScheme::smart) {
          // Two faces per step (fv::smart_high_face_correction2, bitwise the scalar kernel).
          const __m128d half = _mm_set1_pd(0.5);
          for (; i + 1 <= hi[0] - lo[0]; i += 2) {
            const double* um = u + std::ptrdiff_t(n) + i;
            const double* fq = Fd + std::ptrdiff_t(qf) + i;
            // outward_flux(+1, a, b) = (1 * 0.5) (a + b)
            const __m128d Fout = _mm_mul_pd(half, _mm_add_pd(_mm_loadu_pd(fq + fa), _mm_loadu_pd(fq + fb)));
            _mm_storeu_pd(Fh + std::ptrdiff_t(n) + i, Fout);
            _mm_storeu_pd(Dh + std::ptrdiff_t(n) + i,
                          fv::smart_high_face_correction2(Fout, _mm_loadu_pd(um - sd), _mm_loadu_pd(um),
                                                          _mm_loadu_pd(um + sd), _mm_loadu_pd(um + 2 * sd)));
          }
        }
#endif
        for (; i <= hi[0] - lo[0]; ++i) {
          const std::ptrdiff_t m = std::ptrdiff_t(n) + i, q = std::ptrdiff_t(qf) + i;
          const double Fout = fv::outward_flux(+1, Fd[q + fa], Fd[q + fb]);
          Fh[m] = Fout;
          if (Scheme != ConvectionScheme::upwind)
            Dh[m] = fv::high_face_correction(Scheme, Fout, u[m - sd], u[m], u[m + sd], u[m + 2 * sd]);
        }
      });
    }
  }

  double cell_imbalance(std::size_t r) const {
    const std::size_t cell = m_.pcell[r];
    const auto& n = m_.cells[r];
    double out[3];
    for (int d = 0; d < 3; ++d) {
      const std::size_t q = m_.flux[d].index(n[0], n[1], n[2]);
      out[d] = m_.flux[d].values[q + std::size_t(fs_[d][d])] - m_.flux[d].values[q];
    }
    return fv::mass_imbalance(f_.void_fraction.values[cell], f_.density.values[cell], m_.eps_old.values[cell],
                              m_.rho_old.values[cell], V_, inv_dt_, out[0], out[1], out[2]);
  }
  // max |mass imbalance| / (rho_ref u_ref A_z) over the cells.
  double mass_residual(double u_ref) const {
    const double v = m_.ranks.max(max_over_set(kLightThreads, m_.own_cells, [&](std::size_t r) {
      return std::fabs(cell_imbalance(r));
    }));
    return v / (reference_density() * u_ref * grid_.face_area(2));
  }

  // Whether the momentum assembly writes the coefficients d of the velocity correction: with
  // SIMPLEC and no under-relaxation the row sum it needs is the assembled row's, and the
  // assembly has the row and the face's void fraction at hand.
  bool d_in_assembly() const {
    return st_.coupling == PressureCoupling::simplec && st_.momentum_relaxation == 1.0;
  }

  // Momentum predictor of lattice c: under-relaxation, the SIMPLEC (or SIMPLE) coefficients d,
  // the solve, and the new velocities with their halo.
  void predict_velocity(int c) {
    auto t_asm = Clock::now();
    StencilMatrix& M = m_.momentum[c];
    const std::size_t nrow = m_.mrows[c].size();
    const double Ac = grid_.face_area(c);
    const double alpha = st_.momentum_relaxation;
    const SparseMatrix& A = M.matrix();
    const int* outer = A.outerIndexPtr();
    const double* val = A.valuePtr();
    const double* eps = f_.void_fraction.values.data();
    const std::size_t csc = std::size_t(cs_[c]);
    const RowSet& own = m_.own[c];
    // With SIMPLEC and no under-relaxation the assembly wrote d (assemble_momentum_rows).
    if (!d_in_assembly()) for_set(kLightThreads, own, [&](std::size_t r) {
      const double ap = m_.a_diag[c][r];
      if (alpha != 1.0) {
        M.add_diagonal(r, ap / alpha - ap);
        M.rhs()[Eigen::Index(r)] += (1.0 - alpha) / alpha * ap * m_.x[c][Eigen::Index(r)];
      }
      double rowsum = 0.0;
      if (st_.coupling == PressureCoupling::simplec) {
        for (int q = outer[r]; q < outer[r + 1]; ++q) rowsum += val[q];
      } else {
        rowsum = m_.a_diag[c][r] / alpha;
      }
      const MomentumRow& mr = m_.mrows[c][r];
      m_.d_coef[c][r] = fv::velocity_correction_coefficient(fv::face_mean(eps[mr.cell - csc], eps[mr.cell]), Ac, rowsum);
    });
    rep_.timings.assemble_s += seconds_since(t_asm);
    if (nrow == 0) return;
    auto t_sol = Clock::now();
    // The pressure equation reads d on the faces of the slab's cells, the top ones owned by the
    // rank above; the correction reads all of it. (Without a decomposition `own` is every row, the
    // halo and the exchanges are empty.)
    if (m_.split) m_.window_exchange[c].exchange(m_.d_coef[c].data(), m_.ranks);
    const MomentumSolveSettings& ms = st_.momentum_solver;
    // Without under-relaxation the system and the guess are the assembly's, and so is the first
    // residual (summed in the order of a compressed-row product; the halo rows hold the same
    // velocities on every rank of the window).
    const LinearSolveResult lr =
        ms.kind == MomentumSolverKind::hypre_bicgstab
            ? s_.hypre_momentum(c).solve(M.matrix(), M.rhs(), m_.x[c], ms.tolerance, ms.max_iterations)
            : bicgstab_rows(M.matrix(), M.rhs(), m_.x[c], own, m_.halo[c], m_.ranks, ms.tolerance, ms.max_iterations,
                            m_.krylov, M.diagonal_slots(), alpha == 1.0 ? m_.residual[c].data() : nullptr);
    if (m_.split) m_.window_exchange[c].exchange(m_.x[c].data(), m_.ranks);
    rep_.momentum_iterations += lr.iterations;
    rep_.timings.solve_s += seconds_since(t_sol);
    auto t_other = Clock::now();
    double* u = f_.velocity[c].values.data();
    for_set(kLightThreads, m_.win[c], [&](std::size_t r) { u[m_.mrows[c][r].u] = m_.x[c][Eigen::Index(r)]; });
    fill_velocity_halo(s_.layout_, c, f_.velocity[c], bv_, f_.void_fraction, m_.window);
    rep_.timings.other_s += seconds_since(t_other);
  }

  // The pressure-correction equation of the current fluxes and coefficients d.
  void assemble_pressure() {
    CellStencil& P = m_.pressure;
    const double* eps = f_.void_fraction.values.data();
    const double* rho = f_.density.values.data();
    const RowSet& own = m_.own_cells;
    const double area[3] = {grid_.face_area(0), grid_.face_area(1), grid_.face_area(2)};
    const double* const dcoef[3] = {m_.d_coef[0].data(), m_.d_coef[1].data(), m_.d_coef[2].data()};
    const double* const vel[3] = {f_.velocity[0].values.data(), f_.velocity[1].values.data(),
                                  f_.velocity[2].values.data()};
    auto row = [&](std::size_t r) __attribute__((always_inline)) {
      const std::size_t cell = m_.pcell[r];
      double diag = fv::pressure_time_coefficient(eps[cell], psi_, V_, inv_dt_);
      P.rhs[r] = -cell_imbalance(r);
      const auto& kind = m_.pkind[r];
      const auto& faces = m_.pfaces[r];
#pragma GCC unroll 6
      for (int l = 0; l < 6; ++l) {
        double link = 0.0;
        if (kind[l] != PressureLink::closed) {
          const int d = kLinkAxis[l];
          const PressureFace& pf = faces[l];
          const double eps_f = fv::face_mean(eps[pf.cell_l], eps[pf.cell_r]);
          const double rho_f = fv::face_mean(rho[pf.cell_l], rho[pf.cell_r]);
          const double A = area[d];
          const double dc = dcoef[d][pf.mrow];
          if (kind[l] == PressureLink::outlet) {
            diag += fv::pressure_outlet(eps_f, rho_f, dc, A);
          } else {
            const double uout = kLinkSide[l] * vel[d][pf.face];
            const fv::PressureFaceCoefficients pc = fv::pressure_face(eps_f, rho_f, dc, A, psi_, uout);
            diag += pc.self;
            link = pc.neighbour;
          }
        }
        P.link[l][r] = link;
      }
      P.diag[r] = diag;
    };
    // Runs of cells W at a time (bitwise `row`'s numbers, row_kernels.hpp), the rest row by row.
    const PressureRunKernel kernel = m_.rows_kernel.pressure_run;
    const std::size_t W = std::size_t(m_.rows_kernel.width);
    PressureRowFields pr;
    pr.eps = eps, pr.rho = rho, pr.eps0 = m_.eps_old.values.data(), pr.rho0 = m_.rho_old.values.data();
    for (int d = 0; d < 3; ++d) {
      pr.flux[d] = m_.flux[d].values.data();
      pr.flux_stride[d] = fs_[d][d];
      pr.velocity[d] = vel[d];
      pr.d_coef[d] = dcoef[d];
      pr.area[d] = area[d];
    }
    pr.psi = psi_, pr.volume = V_, pr.inv_dt = inv_dt_;
    pr.diag = P.diag.data(), pr.rhs = P.rhs.data();
    for (int l = 0; l < 6; ++l) pr.link[l] = P.link[l].data();
    const std::uint32_t* run = m_.pressure_run_length.data();
    for_blocks(nt_, own, [&](std::size_t r, std::size_t e, std::size_t) {
      while (r < e) {
        const std::size_t len = kernel != nullptr ? std::min<std::size_t>(run[r], e - r) : 0;
        if (len == 0) {
          row(r++);
          continue;
        }
        const std::size_t n = len / W * W > 0 ? len / W * W : len;
        const PressureRunKernel k = len / W * W > 0 ? kernel : m_.rows_kernel.pressure_run_one;
        PressureRunStart st;
        st.cell = m_.pcell[r];
        const auto& nd = m_.cells[r];
        for (int d = 0; d < 3; ++d) st.flux[d] = m_.flux[d].index(nd[0], nd[1], nd[2]);
        for (int l = 0; l < 6; ++l) {
          st.kind[l] = m_.pkind[r][l];
          const PressureFace& pf = m_.pfaces[r][l];
          st.face[l] = pf.face, st.cell_l[l] = pf.cell_l, st.cell_r[l] = pf.cell_r, st.mrow[l] = pf.mrow;
        }
        k(pr, st, r, n);
        r += n;
      }
    });
  }

  // Solves for p'; false if it is not finite.
  bool solve_pressure() {
    std::fill(m_.pc.begin(), m_.pc.end(), 0.0);
    const LinearSolveResult lr = m_.p_solver->solve(m_.pressure, m_.pc);
    if (m_.split) m_.cell_exchange.exchange(m_.pc.data(), m_.ranks);
    rep_.pressure_iterations += lr.iterations;
    ++rep_.pressure_solves;
    if (st_.log_iterations)
      std::printf(
          "    pressure solve: %d iterations, relative residual %.2e%s, set-up %.2e s, "
          "iterations %.2e s\n",
          lr.iterations, lr.relative_residual, lr.converged ? "" : " (not converged)", lr.setup_s,
          lr.iterate_s);
    for (double v : m_.pc)
      if (!std::isfinite(v)) return false;
    return true;
  }

  // u -= d grad p', p += alpha_p p', rho = psi p, with their halos.
  void correct() {
    const BoundaryLayout& lay = s_.layout_;
    double* pcorr = m_.p_corr.values.data();
    const RowSet& wc = m_.win_cells;
    for_set(kLightThreads, wc, [&](std::size_t r) { pcorr[m_.pcell[r]] = m_.pc[r]; });
    fill_cell_halo(lay, m_.p_corr, CellHalo::pressure, 0.0, m_.window);
    for (int c = 0; c < 3; ++c) {
      double* u = f_.velocity[c].values.data();
      const std::size_t csc = std::size_t(cs_[c]);
      const auto& rows = m_.mrows[c];
      const auto& dc = m_.d_coef[c];
      for_set(kLightThreads, m_.win[c], [&](std::size_t r) {
        const MomentumRow& mr = rows[r];
        u[mr.u] -= dc[r] * (pcorr[mr.cell] - pcorr[mr.cell - csc]);
      });
      fill_velocity_halo(lay, c, f_.velocity[c], bv_, f_.void_fraction, m_.window);
    }
    const double ap = st_.pressure_relaxation;
    double* pp = f_.pressure.values.data();
    for_set(kLightThreads, wc, [&](std::size_t r) {
      const std::size_t cell = m_.pcell[r];
      pp[cell] += ap * pcorr[cell];
    });
    fill_cell_halo(lay, f_.pressure, CellHalo::pressure, pout_, m_.window);
    update_density();
  }

  void finish() {
    if (m_.ranks.distributed()) {
      const bool whole = !m_.view || m_.whole_at_end;
      s_.gather_fields(whole);
      ++(whole ? m_.ends_whole : m_.ends_view);
    }
    s_.refresh(t1_);
    m_.t_fields = t1_;
    m_.eps_old.values = f_.void_fraction.values;
  }

 private:
  // rho = psi p over the window's layers (halos included; every layer without a decomposition).
  void update_density() {
    const GridField& p = f_.pressure;
    if (m_.window.bounded(0)) {  // a window cut along x is not one block: the whole array
      double* rho = f_.density.values.data();
      const double* pp = p.values.data();
      for_rows(kLightThreads, p.values.size(), [&](std::size_t q) { rho[q] = psi_ * pp[q]; });
      return;
    }
    const int h = p.grid.halo, nz = p.grid.cells[2];
    const int k0 = std::clamp(m_.window.lo[2], -h, nz + h), k1 = std::clamp(m_.window.hi[2], -h, nz + h);
    if (k1 <= k0) return;
    const std::size_t q0 = p.index(-h, -h, k0), q1 = k1 == nz + h ? p.values.size() : p.index(-h, -h, k1);
    double* rho = f_.density.values.data() + q0;
    const double* pp = p.values.data() + q0;
    for_rows(kLightThreads, q1 - q0, [&](std::size_t q) { rho[q] = psi_ * pp[q]; });
  }

  GasSolver& s_;
  Impl& m_;
  GasFields& f_;
  const SolverSettings& st_;
  const StaggeredGrid& grid_;
  StepReport& rep_;
  double t_, t1_, inv_dt_, V_, mu_, psi_, pout_ = 0.0, uwall_ = 0.0;
  int nt_;
  Eigen::Vector3d g_;
  BoundaryValues bv_;
  std::array<std::ptrdiff_t, 3> cs_;
  std::array<std::array<std::ptrdiff_t, 3>, 3> fs_;  // strides of lattice c (velocity and flux)
  double dcoef_[3];
};

StepReport GasSolver::try_step(double t, double dt) {
  const SolverSettings& st = config_.solver;
  const EigenThreadScope eigen_threads(st.eigen_threads);
  StepReport rep;
  rep.dt = dt;
  rep.t_end = t + dt;
  auto t_other = Clock::now();
  Step step(*this, t, dt, rep);
  step.start();
  rep.timings.other_s += seconds_since(t_other);
  rep.timings.whole_s += seconds_since(t_other);

  bool ok = false, finite = true;
  for (int it = 0; it <= st.max_iterations; ++it) {
    t_other = Clock::now();
    step.fluxes();
    step.divergence();
    const double u_ref = std::max({std::fabs(step.boundary_values().inlet_superficial_velocity),
                                   step.max_abs_velocity(), st.velocity_scale});
    rep.timings.other_s += seconds_since(t_other);

    // Residuals of the current iterate (and the momentum systems they come from).
    auto t_asm = Clock::now();
    double mom_res = 0.0;
    for (int c = 0; c < 3; ++c) mom_res = std::max(mom_res, step.assemble_momentum(c, u_ref));
    const double mass_res = step.mass_residual(u_ref);
    rep.timings.assemble_s += seconds_since(t_asm);
    rep.mass_residual = mass_res;
    rep.momentum_residual = mom_res;
    if (st.log_iterations) std::printf("  it %d mass %.3e mom %.3e\n", it, mass_res, mom_res);
    if (!std::isfinite(mass_res) || !std::isfinite(mom_res) ||
        std::max(mass_res, mom_res) > st.divergence_residual) {
      finite = false;
      break;
    }
    if (it > 0 && mass_res < st.mass_tolerance && mom_res < st.momentum_tolerance) {
      ok = true;
      break;
    }
    if (it == st.max_iterations) break;
    rep.iterations = it + 1;

    for (int c = 0; c < 3; ++c) step.predict_velocity(c);

    for (int corr = 0; corr < st.pressure_correctors; ++corr) {
      t_other = Clock::now();
      step.fluxes();
      rep.timings.other_s += seconds_since(t_other);
      t_asm = Clock::now();
      step.assemble_pressure();
      rep.timings.assemble_s += seconds_since(t_asm);
      auto t_sol = Clock::now();
      finite = step.solve_pressure();
      rep.timings.solve_s += seconds_since(t_sol);
      rep.timings.pressure_solve_s += seconds_since(t_sol);
      if (!finite) break;
      t_other = Clock::now();
      step.correct();
      rep.timings.other_s += seconds_since(t_other);
    }
    if (!finite) break;
  }
  rep.converged = ok && finite;
  if (!rep.converged) {
    step.restore();
    return rep;
  }
  t_other = Clock::now();
  step.finish();
  rep.timings.other_s += seconds_since(t_other);
  rep.timings.whole_s += seconds_since(t_other);
  return rep;
}

}  // namespace vb::gas
