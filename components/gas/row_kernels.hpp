#pragma once
// The gas's row loops several rows at a time (SIMD): the momentum rows, the SMART face pass of
// the momentum assembly and the pressure-correction rows.
//
// Rows that follow each other along x with the same links (a run: consecutive rows, nodes and
// cells, one RowPattern) read and write consecutive memory, so W of them go through one pass of
// W-lane vector arithmetic. On the paper's grid, five cells deep, nearly half the rows touch a
// wall, so the patterns cover walls, images and fixed values as well as plain interior rows.
//
// Each lane does exactly the scalar assembly's IEEE operations in its order (the translation
// units are compiled with FMA contraction off), so the matrix, right-hand side, a_P, guess and
// residual are bitwise those of GasSolver's row-by-row loop, which stays the reference
// (GasRowKernels tests) and assembles every row that is not in a run of W; likewise the faces
// and the pressure rows.
#include <cstddef>
#include <string>

namespace vb::gas {

// How the rows of a run are linked, the same for every row of it (GasSolver builds one per row
// from its links and finds runs of rows that share one). Link l (kLinkAxis / kLinkSide order) is
//   entry:  a stored entry at position pos[l] of the row (-sign anb), plus anb wall_factor U_wall;
//   fold:   its own row (a wall image of itself): sign anb folds into the diagonal;
//   fixed:  a known value: anb (sign u[node + fixed[l]] + wall_factor U_wall) on the right.
// entry_node[q] is the offset of entry q's column from the row's node (the residual reads
// u there, in entry order). A plain row (seven entry links one node away, no wall) stores its
// values as they are; any other row as the scalar loop's 0 + value (StencilMatrix::add_*).
struct RowPattern {
  enum Kind : unsigned char { entry, fold, fixed };
  bool plain = false;
  int length = 0, diag_pos = 0;
  Kind kind[6]{};
  int pos[6]{};
  double sign[6]{}, wall_factor[6]{};
  std::ptrdiff_t fixed_node[6]{};
  std::ptrdiff_t entry_node[7]{};
};

// What the rows of a run read and write; the pointers and strides of one lattice c.
struct MomentumRowFields {
  // Cell fields (flat, halo included) and the lattice's own node fields.
  const double *eps, *rho, *eps0, *rho0, *p, *div;
  const double *u, *u0, *K, *S;
  // The high faces of the control volumes along each axis (GasSolver::high_faces): outward mass
  // flow and deferred correction, by lattice node.
  const double* face_flux[3];
  const double* face_dc[3];
  bool deferred = true;  // false for the upwind scheme (no deferred correction)
  // Outputs, by row: right-hand side, a_P, the guess (the current velocity), the seven values.
  double *b, *x, *a_diag, *val;
  // SIMPLEC's velocity-correction coefficient of each row, eps_f A / (sum of the row's values)
  // (fv::velocity_correction_coefficient); nullptr: not written here.
  double* d_coef = nullptr;
  // Each row's b - A u (the residual before its normalisation), the Krylov solve's first one.
  double* residual = nullptr;
  const int* outer;
  // Row r0 of a run: its node, its cell (the cell above the face: R), the strides.
  std::ptrdiff_t cell_stride;      // of the cell fields along c (R - L)
  std::ptrdiff_t neighbour[6];     // node offsets of the six links (kLinkAxis, kLinkSide)
  double area, gravity, volume, inv_dt, viscosity, diffusion[3], u_ref, wall_velocity;
};

// Rows [r0, r0 + n) (n a multiple of the kernel's width) of one run of pattern `pat`, whose
// first row is node `node` above cell `cell`; returns max(0, residual of each row) as std::max
// would.
using RunKernel = double (*)(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n,
                                   std::size_t node, std::size_t cell);

// The SMART face pass of one lattice line (GasSolver::high_faces) W faces at a time: the first
// count - count % W faces; returns how many.
using SmartFacesKernel = int (*)(int count, const double* flux, std::ptrdiff_t fa, std::ptrdiff_t fb, const double* u,
                                 std::ptrdiff_t stride, double* face_flux, double* face_dc);

// The pressure-correction rows (GasSolver's assemble_pressure) of a run of cells along x whose
// faces follow each other too (consecutive cells, faces, cells either side and momentum rows, the
// same kinds of faces), W at a time.
struct PressureRowFields {
  const double *eps, *rho, *eps0, *rho0;  // cell fields
  const double* flux[3];                  // mass flows of the three face lattices
  std::ptrdiff_t flux_stride[3];          // of flux d along d (the cell's high face from its low one)
  const double* velocity[3];
  const double* d_coef[3];  // SIMPLEC's d by momentum row
  double area[3], psi, volume, inv_dt;
  double *diag, *rhs, *link[6];  // the stencil's rows (CellStencil)
};
// The first cell of a run: its flat index, the flux index of its low faces, and per link the kind
// (0 closed, 1 interior, 2 outlet: PressureLink::Kind) and the face's flux node, the cells below
// and above it and its momentum row.
struct PressureRunStart {
  std::size_t cell = 0, flux[3]{};
  unsigned char kind[6]{};
  std::size_t face[6]{}, cell_l[6]{}, cell_r[6]{}, mrow[6]{};
};
// Rows [r0, r0 + n) (n a multiple of the width) of the run starting with s.
using PressureRunKernel = void (*)(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0,
                                   std::size_t n);

struct GasRowKernels {
  RunKernel run = nullptr;  // nullptr: every row through the scalar loop
  SmartFacesKernel smart_faces = nullptr;  // nullptr: two faces at a time (SSE2) or one
  PressureRunKernel pressure_run = nullptr;  // nullptr: every pressure row through the scalar loop
  // The same kernels one row at a time, for the rows of a run beyond its last multiple of the
  // width (cheaper than the general loops, which look each link up).
  RunKernel run_one = nullptr;
  PressureRunKernel pressure_run_one = nullptr;
  int width = 1;
  const char* name = "scalar";
};

// request: "auto" (the widest the CPU has), "scalar", "sse2", "avx2" or "avx512"; a ConfigError
// for an unknown one or one the CPU lacks.
GasRowKernels gas_row_kernels(const std::string& request);

}  // namespace vb::gas
