#pragma once
// A momentum lattice's system solved through hypre's Struct interface (solver.momentum_solver:
// hypre_bicgstab): BiCGSTAB with hypre's diagonal scaling, over the gas's ranks, each rank's
// block of rows (its box of the lattice's nodes, in box order) its Struct box. The same method as
// bicgstab_rows (rank_slabs.hpp: BiCGSTAB with the Jacobi preconditioner), in hypre's
// implementation, so the split solve is hypre's for the momentum as for the pressure.
//
// The lattice's index space is its active nodes; a periodic axis is hypre's periodic axis with
// the active nodes as its period. The matrix comes as the compressed rows the assembly wrote,
// each link's entry where StencilMatrix::link_slot puts it: a link folded into the diagonal (a
// wall's image) or onto a fixed node (the right-hand side has it) is a zero stencil entry, and a
// link that shares its entry with another one of its row (a periodic axis of two nodes) gives the
// entry to the first of them.
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "components/gas/linear_solver.hpp"
#include "components/gas/rank_slabs.hpp"

namespace vb::gas {

struct HypreMomentumLattice {
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};  // the active nodes, inclusive
  std::array<bool, 3> periodic{false, false, false};
  std::array<int, 3> box_lo{0, 0, 0}, box_hi{-1, -1, -1};  // this rank's nodes, inclusive (empty: none)
  std::size_t first_row = 0;  // of this rank's block
};

class HypreMomentumSolver {
 public:
  // entry_slot[t][e]: for the rank's row first_row + t, where stencil entry e (0: the centre,
  // 1 + l: link l, -x +x -y +y -z +z) sits in the matrix's values, or -1 for a zero entry.
  HypreMomentumSolver(const HypreMomentumLattice& lattice, std::vector<std::array<int, 7>> entry_slot,
                      const GasRanks& ranks);
  ~HypreMomentumSolver();
  HypreMomentumSolver(const HypreMomentumSolver&) = delete;
  HypreMomentumSolver& operator=(const HypreMomentumSolver&) = delete;
  // Solves the rank's rows to ||b - A x|| <= tolerance ||b|| (over all ranks); x holds the guess
  // in the rank's rows on entry and the solution there on return.
  LinearSolveResult solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
                          int max_iterations);

 private:
  struct Hypre;
  std::unique_ptr<Hypre> h_;
  HypreMomentumLattice lat_;
  std::vector<std::array<int, 7>> slot_;
  GasRanks ranks_;
  std::vector<double> values_;
};

}  // namespace vb::gas
