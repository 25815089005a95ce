#pragma once
// The inside of GasSolver, shared by its source files (gas_solver.cpp: assembly and solution;
// gas_state.cpp: checkpoints and input checks). Not part of the component's interface.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "components/gas/gas_solver.hpp"
#include "components/gas/hypre_momentum.hpp"
#include "components/gas/row_kernels.hpp"

namespace vb::gas {
namespace detail {

// A link of a momentum unknown to its neighbour along one direction, resolved through the
// boundary rules: value = sign * u[node] + wall_factor * U_wall, where node is an unknown
// (column >= 0, possibly the row itself) or a fixed boundary face (column < 0).
struct MomentumLink {
  int column = -1;
  std::array<int, 3> node{0, 0, 0};
  double sign = 1.0;
  double wall_factor = 0.0;
};

// A face of a pressure cell: the neighbour cell's row (or -1), the face node on lattice `axis`,
// and whether the face is an active unknown, the outlet (Dirichlet) or closed/fixed.
struct PressureLink {
  enum Kind { closed, interior, outlet } kind = closed;
  int column = -1;
  std::array<int, 3> face{0, 0, 0};
};

// Flat indices of a momentum row: its node on lattice c, the cell above it along c (R; the cell
// below is R - cell stride), and the node with the same (i, j, k) on each flux lattice.
struct MomentumRow {
  std::size_t u = 0;
  std::size_t cell = 0;
  std::array<std::size_t, 3> flux{0, 0, 0};
  std::array<std::size_t, 6> fixed{0, 0, 0, 0, 0, 0};  // flat node of a fixed link (column < 0)
};

// Flat indices of a pressure row's face: the face node, the cells below (L) and above (R) it
// along the face's axis, and the face's row in that momentum system. 32-bit: the assembly
// streams six of them per cell, and half the bytes is a measurable part of its time (the
// constructor checks that the fields fit).
struct PressureFace {
  std::uint32_t face = 0, cell_l = 0, cell_r = 0, mrow = 0;
};

}  // namespace detail

// The mass flow through the faces of the three lattices (the assembly reads it; gas_solver.cpp):
// the nodes of each flux lattice from one ghost layer below to one above, those along
// window.axis cut to [window.k0, window.k1) (a rank's window; all of them by default).
void mass_fluxes(const StaggeredGrid& grid, const GasFields& f, std::array<GridField, 3>& flux, const NodeWindow& window = {});

struct GasSolver::Impl {
  std::array<std::vector<detail::MomentumRow>, 3> mrows;
  std::vector<std::size_t> pcell;
  std::vector<std::array<detail::PressureFace, 6>> pfaces;
  std::vector<std::array<unsigned char, 6>> pkind;  // PressureLink::Kind of each face of a cell
  // The cells that follow cell row r along x with faces that follow its faces, r included (a
  // run the pressure row kernel assembles W at a time, row_kernels.hpp).
  std::vector<std::uint32_t> pressure_run_length;
  GridField eps_old, rho_old, p_old, div, p_corr;
  std::array<GridField, 3> u_old, flux;
  double psi = 0.0;

  std::array<std::vector<std::array<int, 3>>, 3> rows;  // active nodes of each lattice
  std::array<std::vector<std::array<detail::MomentumLink, 6>>, 3> links;
  std::array<std::vector<unsigned char>, 3> interior;  // 1: a row of seven plain links
  // The rows that follow row r along x with its links, r included (consecutive rows, nodes and
  // cells of one pattern: a run the SIMD kernel assembles W at a time, row_kernels.hpp), and
  // row r's pattern; run 0 for a row no pattern describes.
  std::array<std::vector<std::uint32_t>, 3> run_length, pattern_of;
  std::array<std::vector<RowPattern>, 3> patterns;
  void find_row_patterns(int c);  // fills the three above for lattice c (gas_solver.cpp)
  GasRowKernels rows_kernel;
  std::array<std::vector<std::size_t>, 3> entry_node;  // the lattice node of each stored entry's column
  std::array<StencilMatrix, 3> momentum;
  std::array<std::vector<double>, 3> a_diag, d_coef;
  std::array<std::vector<double>, 3> residual;  // b - A u of each row at its assembly
  std::array<Eigen::VectorXd, 3> x;
  Eigen::VectorXd res;
  // The high faces of the momentum control volumes of the lattice being assembled, per axis d
  // and by the lattice's flat node index: the outward mass flow and the deferred correction
  // (each face serves the two rows on its sides; gas_solver.cpp, assemble_momentum_rows).
  std::array<std::vector<double>, 3> face_flux, face_dc;

  std::vector<std::array<int, 3>> cells;
  std::vector<std::array<detail::PressureLink, 6>> plinks;
  CellStencil pressure;
  std::vector<double> pc;

  // Over ranks (SolverSettings::decomposition): the rows each rank assembles and solves, this
  // rank's (own*) and every rank's (ranges*), and the momentum products' halos. Without a
  // decomposition `own` is every row and `ranks` one process.
  GasRanks ranks;
  bool split = false;  // solver.decomposition is not none (on any rank count)
  std::array<int, 2> rank_grid{1, 1};  // the boxes: columns along x, rows along z
  std::array<RowSet, 3> own;
  RowSet own_cells;
  // The owned rows' first and last node along each axis, per lattice.
  std::array<std::array<int, 3>, 3> own_first{}, own_last{};
  std::array<std::vector<RowSet>, 3> ranges;
  std::vector<RowSet> cell_ranges;
  std::array<RowHalo, 3> halo;
  // Every rank's window of each system (the rows whose values its light stages keep current:
  // its own and the neighbours' within kWindowLayers cell layers, gas_solver.cpp) and this
  // rank's window as a box of nodes (unbounded without a decomposition); the exchanges that keep
  // them current.
  std::array<std::vector<RowSet>, 3> windows;
  std::vector<RowSet> cell_windows;
  std::array<RowSet, 3> win;
  RowSet win_cells;
  NodeWindow window;
  NodeWindow owned_nodes;  // this rank's own nodes (every node without a decomposition)
  std::array<WindowExchange, 3> window_exchange;
  RankBoxes boxes, window_boxes;  // every rank's nodes and window (GasSolver::rank_boxes, rank_windows)
  WindowExchange cell_exchange;
  // GasSolver::read_boxes: each system's rows this rank receives at a step's end (from the
  // owners of the rows in its window and read box) and the rows then current on it (its own and
  // those), for each lattice and the cells; `whole` while the fields are whole on every rank.
  bool view = false, whole_at_end = true, whole = true, poison_stale = false;
  std::vector<std::array<int, 4>> view_boxes;  // every rank's, over all readers
  std::vector<std::pair<const void*, std::vector<std::array<int, 4>>>> readers;
  std::array<WindowExchange, 3> view_exchange;
  WindowExchange view_cell_exchange;
  std::array<RowSet, 3> current;
  RowSet current_cells;
  double t_fields = 0.0;  // the time of the fields (the last step's end)
  std::int64_t ends_whole = 0, ends_view = 0;  // steps that ended with the fields whole, or on the views
  RowKrylovWork krylov;
  std::array<std::unique_ptr<HypreMomentumSolver>, 3> hypre_momentum;  // made at the first solve

  std::unique_ptr<PressureSolver> p_solver;
  int threads = 1;  // of the row loops, from SolverSettings::threads and the grid size
  double dt_next = 0.0;
};


}  // namespace vb::gas
