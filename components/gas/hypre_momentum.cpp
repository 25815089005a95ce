#include "components/gas/hypre_momentum.hpp"

#include <HYPRE_struct_ls.h>
#include <HYPRE_utilities.h>

#include <chrono>
#include <cmath>

#include "components/gas/pressure_solver.hpp"

namespace vb::gas {

namespace {
// Stencil entry 0 is the node itself, entry 1 + l its neighbour across link l.
constexpr HYPRE_Int kOffsets[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                      {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
}  // namespace

struct HypreMomentumSolver::Hypre {
  MPI_Comm comm = MPI_COMM_SELF;
  HYPRE_StructGrid grid{};
  HYPRE_StructStencil stencil{};
  HYPRE_StructMatrix a{};
  HYPRE_StructVector b{}, x{};
  HYPRE_StructSolver krylov{}, scale{};
  bool solver_ready = false;
  HYPRE_Int lo[3], hi[3];
  bool mine = false;
};

HypreMomentumSolver::HypreMomentumSolver(const HypreMomentumLattice& lattice, std::vector<std::array<int, 7>> entry_slot,
                                         const GasRanks& ranks)
    : h_(std::make_unique<Hypre>()), lat_(lattice), slot_(std::move(entry_slot)), ranks_(ranks) {
  ensure_hypre_initialised();
  Hypre& h = *h_;
  h.comm = ranks.distributed() ? ranks.comm() : MPI_COMM_SELF;
  h.mine = !slot_.empty();
  for (int d = 0; d < 3; ++d) h.lo[d] = lattice.box_lo[std::size_t(d)], h.hi[d] = lattice.box_hi[std::size_t(d)];
  HYPRE_StructGridCreate(h.comm, 3, &h.grid);
  if (h.mine) HYPRE_StructGridSetExtents(h.grid, h.lo, h.hi);
  HYPRE_Int period[3] = {0, 0, 0};
  // (A periodic axis of one node links each node to itself: the assembly folded that link into
  // the diagonal, and hypre gets no period there, as the pressure's solve.)
  for (int d = 0; d < 3; ++d) {
    const int n = lattice.hi[std::size_t(d)] - lattice.lo[std::size_t(d)] + 1;
    if (lattice.periodic[std::size_t(d)] && n > 1) period[d] = n;
  }
  HYPRE_StructGridSetPeriodic(h.grid, period);
  HYPRE_StructGridAssemble(h.grid);
  HYPRE_StructStencilCreate(3, 7, &h.stencil);
  for (int e = 0; e < 7; ++e) HYPRE_StructStencilSetElement(h.stencil, e, const_cast<HYPRE_Int*>(kOffsets[e]));
  HYPRE_StructMatrixCreate(h.comm, h.grid, h.stencil, &h.a);
  HYPRE_StructMatrixInitialize(h.a);
  HYPRE_StructVectorCreate(h.comm, h.grid, &h.b);
  HYPRE_StructVectorInitialize(h.b);
  HYPRE_StructVectorCreate(h.comm, h.grid, &h.x);
  HYPRE_StructVectorInitialize(h.x);
}

HypreMomentumSolver::~HypreMomentumSolver() {
  Hypre& h = *h_;
  if (h.solver_ready) HYPRE_StructBiCGSTABDestroy(h.krylov);
  HYPRE_StructVectorDestroy(h.x);
  HYPRE_StructVectorDestroy(h.b);
  HYPRE_StructMatrixDestroy(h.a);
  HYPRE_StructStencilDestroy(h.stencil);
  HYPRE_StructGridDestroy(h.grid);
}

LinearSolveResult HypreMomentumSolver::solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                             double tolerance, int max_iterations) {
  Hypre& h = *h_;
  LinearSolveResult r;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = slot_.size(), r0 = lat_.first_row;
  if (x.size() != b.size()) x = Eigen::VectorXd::Zero(b.size());
  double bb = 0.0;
  for (std::size_t t = 0; t < n; ++t) bb += b[Eigen::Index(r0 + t)] * b[Eigen::Index(r0 + t)];
  bb = ranks_.sum(bb);  // every rank takes the same branch
  if (bb == 0.0) {
    for (std::size_t t = 0; t < n; ++t) x[Eigen::Index(r0 + t)] = 0.0;
    return r;
  }
  // Each stencil entry from its own array over the box's rows (hypre reads one entry's values
  // contiguously).
  const double* val = a.valuePtr();
  values_.resize(n);
  for (int e = 0; e < 7; ++e) {
    for (std::size_t t = 0; t < n; ++t) {
      const int q = slot_[t][std::size_t(e)];
      values_[t] = q >= 0 ? val[q] : 0.0;
    }
    HYPRE_Int entry = e;
    if (h.mine) HYPRE_StructMatrixSetBoxValues(h.a, h.lo, h.hi, 1, &entry, values_.data());
  }
  HYPRE_StructMatrixAssemble(h.a);
  if (h.mine) {
    HYPRE_StructVectorSetBoxValues(h.b, h.lo, h.hi, const_cast<double*>(b.data() + r0));
    HYPRE_StructVectorSetBoxValues(h.x, h.lo, h.hi, x.data() + r0);
  }
  HYPRE_StructVectorAssemble(h.b);
  HYPRE_StructVectorAssemble(h.x);
  if (!h.solver_ready) {
    // Diagonal scaling reads the matrix's diagonal at each application: set up once, it serves
    // every later matrix of the same pattern.
    HYPRE_StructBiCGSTABCreate(h.comm, &h.krylov);
    HYPRE_StructBiCGSTABSetLogging(h.krylov, 1);
    HYPRE_StructBiCGSTABSetPrecond(h.krylov, HYPRE_StructDiagScale, HYPRE_StructDiagScaleSetup, h.scale);
    HYPRE_StructBiCGSTABSetup(h.krylov, h.a, h.b, h.x);
    h.solver_ready = true;
  }
  HYPRE_StructBiCGSTABSetTol(h.krylov, tolerance);
  HYPRE_StructBiCGSTABSetMaxIter(h.krylov, max_iterations);
  const auto t1 = std::chrono::steady_clock::now();
  HYPRE_StructBiCGSTABSolve(h.krylov, h.a, h.b, h.x);
  HYPRE_Int its = 0;
  double res = 0.0;
  HYPRE_StructBiCGSTABGetNumIterations(h.krylov, &its);
  HYPRE_StructBiCGSTABGetFinalRelativeResidualNorm(h.krylov, &res);
  if (h.mine) HYPRE_StructVectorGetBoxValues(h.x, h.lo, h.hi, x.data() + r0);
  return hypre_solve_result(int(its), res, tolerance, x.data() + r0, n, t0, t1);
}

}  // namespace vb::gas
