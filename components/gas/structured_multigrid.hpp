#pragma once
// A geometric multigrid of our own for the 7-point cell stencils of the pressure correction,
// working on the stencil arrays themselves (no sparse matrices).
//
//   coarsening   2 x 2 x 2 agglomeration of cells (an axis of one cell is not coarsened, an odd
//                count leaves a last cell of one), down to at most 64 cells, which are solved
//                exactly (dense LU);
//   coarse grids Galerkin with piecewise-constant transfer, A_c = P^T A P, which keeps a 7-point
//                stencil: a coarse link is the sum of the fine links across the coarse face, the
//                links inside an aggregate fold into its diagonal;
//   smoothing    red-black Gauss-Seidel, one sweep of each colour before and after the coarse
//                correction (lexicographic where a periodic axis of odd length breaks the
//                colouring); the coarse correction is scaled by `correction_scale`, the usual
//                remedy for the too-small energy of piecewise-constant interpolation (Braess
//                1995, Numer. Math. 71:49);
//   Krylov       BiCGSTAB (van der Vorst 1992) with one V-cycle as the preconditioner.
//
// Threads: the smoother, residuals and vector updates run over planes of cells with OpenMP;
// red-black ordering makes a sweep independent of the order of updates, and dot products are
// summed over fixed blocks of rows in block order, so the result does not depend on the thread
// count at all.
#include <Eigen/Dense>
#include <array>
#include <vector>

#include "components/gas/pressure_solver.hpp"

namespace vb::gas {

class StructuredMultigrid {
 public:
  struct Options {
    double correction_scale = 1.0;
    int pre_sweeps = 1, post_sweeps = 1;
    std::size_t coarsest_rows = 64;
    int threads = 1;
  };
  StructuredMultigrid() = default;
  explicit StructuredMultigrid(Options o) : o_(o) {}
  // Builds the hierarchy for the values of `a` (its pattern may differ from the last call's).
  void setup(const CellStencil& a);
  // z = one V-cycle applied to r from a zero guess.
  void apply(const std::vector<double>& r, std::vector<double>& z) const;
  int levels() const { return int(levels_.size()); }
  const CellStencil& level(int l) const { return levels_[std::size_t(l)].a; }

 private:
  struct Level {
    CellStencil a;
    std::vector<double> inv_diag;
    std::array<int, 3> factor{1, 1, 1};  // coarsening factor to the next level, per axis
    bool colourable = true;              // red-black ordering is a true colouring
    mutable std::vector<double> x, b, r;  // x and b: unused on the finest level
  };
  void smooth(const Level& lv, std::vector<double>& x, const std::vector<double>& b, int sweeps,
              bool reverse) const;
  void residual(const Level& lv, const std::vector<double>& x, const std::vector<double>& b,
                std::vector<double>& r) const;
  // x = one V-cycle from level l on A_l x = b (b and x: the level's own vectors below the top).
  void cycle(std::size_t l, const std::vector<double>& b, std::vector<double>& x) const;
  Options o_;
  std::vector<Level> levels_;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_;
};

class StructuredMultigridSolver final : public PressureSolver {
 public:
  StructuredMultigridSolver(const PressureSolverSettings& s, std::array<int, 3> dims,
                            std::array<bool, 3> periodic);
  LinearSolveResult solve(const CellStencil& a, std::vector<double>& x) override;
  std::string name() const override { return "bicgstab+structured multigrid"; }
  const StructuredMultigrid& multigrid() const { return mg_; }

 private:
  PressureSolverSettings s_;
  StructuredMultigrid mg_;
  std::vector<double> r_, r0_, p_, v_, s_vec_, t_, y_, z_;
};

// y = A x over rows of the stencil, threaded over planes (bitwise the same for any thread count).
void stencil_multiply(const CellStencil& a, const std::vector<double>& x, std::vector<double>& y,
                      int threads);

}  // namespace vb::gas
