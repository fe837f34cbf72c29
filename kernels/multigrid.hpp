// Kernels of the multigrid-preconditioned CG pressure solve (MG-PCG; the V-cycle and the
// level hierarchy are in solver/multigrid.cpp, the method and its measurements in
// docs/multigrid.md). The preconditioner M ~ A^-1 is one symmetric V-cycle from a zero guess:
//   per level, fine to coarse:  smooth (zebra lines along anisotropic axes, else red-black
//                               Gauss-Seidel points; or weighted Jacobi),
//                               r = b - A x, r_c = R r                (kernels/mg_transfer.hpp)
//   coarsest level:             x = A_c^+ b, a dense pseudo-inverse   (mg_coarse_solve below)
//   per level, coarse to fine:  x += P x_c, smooth (the same passes in reverse order)
// with the coarse operators of kernels/mg_coarsen.hpp and the smoothers of kernels/mg_smooth.hpp.
// M is a fixed linear operator (a fixed number of sweeps, an exact coarse solve) and symmetric
// (R = P^T, the post-smoother the adjoint of the pre-smoother, A_c^+ symmetric): CG stays valid.
// All-Neumann: A and every coarse operator are singular with the constants as null space; the
// pseudo-inverse removes the coarse null-space component (the "mean removal on the coarsest
// level") and the CG loop projects z = M r onto zero mean (mg_cg_sums, mg_cg_direction), so
// the preconditioner acts on the consistent subspace only.
#pragma once

#include "kernels/mg_coarsen.hpp"
#include "kernels/mg_smooth.hpp"
#include "kernels/mg_transfer.hpp"
#include "kernels/reductions.hpp"

namespace plunge::kernels {

// Dense matrix of the coarsest level (row-major, N x N for N coarse cells).
using MgDense = Kokkos::View<Real**, Kokkos::LayoutRight, MemSpace>;

// Flat index m of cell (i, j, k) in `cells` (z fastest) and back.
KOKKOS_INLINE_FUNCTION int mg_flat_index(const IndexBox& cells, int i, int j, int k) {
  const int n1 = cells.end[1] - cells.begin[1], n2 = cells.end[2] - cells.begin[2];
  return ((i - cells.begin[0]) * n1 + (j - cells.begin[1])) * n2 + (k - cells.begin[2]);
}

KOKKOS_INLINE_FUNCTION void mg_cell_of(const IndexBox& cells, int m, int& i, int& j, int& k) {
  const int n1 = cells.end[1] - cells.begin[1], n2 = cells.end[2] - cells.begin[2];
  k = cells.begin[2] + m % n2;
  j = cells.begin[1] + (m / n2) % n1;
  i = cells.begin[0] + m / (n1 * n2);
}

// x = inverse b on the coarsest level's cells: one thread per row of the dense matrix.
inline void mg_coarse_solve(const IndexBox& cells, const MgDense& inverse, const CellField& b, const CellField& x,
                            const ExecSpace& space = ExecSpace()) {
  const IndexBox c = cells;
  const MgDense inv = inverse;
  const int n = static_cast<int>(c.size());
  Kokkos::parallel_for(
      "mg::coarse_solve", Kokkos::RangePolicy<ExecSpace>(space, 0, n), KOKKOS_LAMBDA(int row) {
        Real s = 0;
        for (int col = 0; col < n; ++col) {
          int i, j, k;
          mg_cell_of(c, col, i, j, k);
          s += inv(row, col) * b(i, j, k);
        }
        int i, j, k;
        mg_cell_of(c, row, i, j, k);
        x(i, j, k) = s;
      });
}

// {r.z, sum z, sum r} over the unknowns (inv_diag > 0): with n the number of unknowns, the
// projected z' = z - (sum z / n) on the unknowns has r.z' = r.z - (sum z / n) sum r.
inline Sums<3> mg_cg_sums(const IndexBox& cells, const CellField& r, const CellField& z, const CellField& inv_diag,
                          const ExecSpace& space = ExecSpace()) {
  Sums<3> s;
  Kokkos::parallel_reduce(
      "mg::cg_sums", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k, Sums<3>& acc) {
        if (inv_diag(i, j, k) > 0) {
          const Real rp = r(i, j, k), zp = z(i, j, k);
          acc[0] += rp * zp;
          acc[1] += zp;
          acc[2] += rp;
        }
      },
      Kokkos::Sum<Sums<3>>(s));
  return s;
}

// p = (z - shift) + beta p on the unknowns, p = 0 elsewhere: the CG direction with the
// projected preconditioned residual of the all-Neumann case.
inline void mg_cg_direction(const IndexBox& cells, Real beta, const CellField& z, Real shift, const CellField& inv_diag,
                            const CellField& p, const ExecSpace& space = ExecSpace()) {
  Kokkos::parallel_for(
      "mg::cg_direction", policy(cells, space), KOKKOS_LAMBDA(int i, int j, int k) {
        p(i, j, k) = inv_diag(i, j, k) > 0 ? z(i, j, k) - shift + beta * p(i, j, k) : Real(0);
      });
}

}  // namespace plunge::kernels
