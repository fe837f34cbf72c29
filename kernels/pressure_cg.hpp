// Kernels of the preconditioned conjugate-gradient solve of the pressure correction A p' = b
// (kernels/poisson.hpp; the host loop is solver/conjugate_gradient.hpp). A is symmetric positive
// (semi-)definite, so CG minimises the A-norm of the error over the Krylov space; Jacobi
// (1 / A_PP) is the baseline preconditioner: at a 1000:1 density ratio it removes the scale of
// the coefficient jump, though not the growth of the iteration count with the grid (multigrid
// does that, docs/architecture.md section 4).
//
// One Jacobi-PCG iteration is three passes, each fused so every array is touched once:
//   pressure::apply_dot   q = A p, p.q                                  (poisson.hpp)
//   pressure::cg_update   x += alpha p, r -= alpha q, r.r, r.D^-1 r      (z = D^-1 r never stored)
//   pressure::cg_direction p = D^-1 r + beta p
// i.e. 16 cell arrays read or written per iteration. Cells with inv_diag = 0 (no open face) are
// not unknowns: their residual is held at zero. The unfused pieces (cg_update, cg_direction)
// serve preconditioners that need z = M^-1 r stored, such as a multigrid V-cycle.
#pragma once

#include "kernels/poisson.hpp"
#include "kernels/reductions.hpp"

namespace plunge::kernels {

// r = (b - shift) - A x and p = D^-1 r on the unknowns (r = p = 0 elsewhere); returns
// {(b - shift).(b - shift), r.r, r.D^-1 r} over the unknowns. `shift` is the mean of b removed in
// the all-Neumann case (0 otherwise).
inline Sums<3> cg_residual_jacobi(const PoissonOperator& op, const CellField& b, Real shift, const CellField& x,
                                  const CellField& inv_diag, const CellField& r, const CellField& p,
                                  const ExecSpace& space = ExecSpace()) {
  const PoissonOperator a = op;
  Sums<3> s;
  Kokkos::parallel_reduce(
      "pressure::residual", policy(a.cells, space),
      KOKKOS_LAMBDA(int i, int j, int k, Sums<3>& acc) {
        const Real d = inv_diag(i, j, k);
        const Real bp = d > 0 ? b(i, j, k) - shift : Real(0);
        const Real rp = d > 0 ? bp - poisson_apply_point(a, x, i, j, k) : Real(0);
        r(i, j, k) = rp;
        p(i, j, k) = d * rp;
        acc[0] += bp * bp;
        acc[1] += rp * rp;
        acc[2] += d * rp * rp;
      },
      Kokkos::Sum<Sums<3>>(s));
  return s;
}

// x += alpha p, r -= alpha q; returns {r.r, r.D^-1 r} with the updated r.
inline Sums<2> cg_update_jacobi(const IndexBox& cells, Real alpha, const CellField& p, const CellField& q,
                                const CellField& inv_diag, const CellField& x, const CellField& r,
                                const ExecSpace& space = ExecSpace()) {
  Sums<2> s;
  Kokkos::parallel_reduce(
      "pressure::cg_update", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k, Sums<2>& acc) {
        x(i, j, k) += alpha * p(i, j, k);
        const Real rp = r(i, j, k) - alpha * q(i, j, k);
        r(i, j, k) = rp;
        acc[0] += rp * rp;
        acc[1] += inv_diag(i, j, k) * rp * rp;
      },
      Kokkos::Sum<Sums<2>>(s));
  return s;
}

// p = D^-1 r + beta p
inline void cg_direction_jacobi(const IndexBox& cells, Real beta, const CellField& r, const CellField& inv_diag,
                                const CellField& p, const ExecSpace& space = ExecSpace()) {
  Kokkos::parallel_for(
      "pressure::cg_direction", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k) { p(i, j, k) = inv_diag(i, j, k) * r(i, j, k) + beta * p(i, j, k); });
}

// General-preconditioner pieces: x += alpha p, r -= alpha q, returns r.r ...
inline Real cg_update(const IndexBox& cells, Real alpha, const CellField& p, const CellField& q, const CellField& x,
                      const CellField& r, const ExecSpace& space = ExecSpace()) {
  Real rr = 0;
  Kokkos::parallel_reduce(
      "pressure::cg_update", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k, Real& acc) {
        x(i, j, k) += alpha * p(i, j, k);
        const Real rp = r(i, j, k) - alpha * q(i, j, k);
        r(i, j, k) = rp;
        acc += rp * rp;
      },
      rr);
  return rr;
}

// ... and p = z + beta p.
inline void cg_direction(const IndexBox& cells, Real beta, const CellField& z, const CellField& p,
                         const ExecSpace& space = ExecSpace()) {
  Kokkos::parallel_for(
      "pressure::cg_direction", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k) { p(i, j, k) = z(i, j, k) + beta * p(i, j, k); });
}

// {sum of b, number of unknowns} over the unknowns (inv_diag > 0): the all-Neumann system is
// consistent only when b sums to zero, so its mean is removed.
inline Sums<2> unknowns_sum(const IndexBox& cells, const CellField& inv_diag, const CellField& b,
                            const ExecSpace& space = ExecSpace()) {
  Sums<2> s;
  Kokkos::parallel_reduce(
      "pressure::rhs_mean", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k, Sums<2>& acc) {
        if (inv_diag(i, j, k) > 0) {
          acc[0] += b(i, j, k);
          acc[1] += 1;
        }
      },
      Kokkos::Sum<Sums<2>>(s));
  return s;
}

// Removes the volume-weighted mean of x over the unknowns (the physical mean pressure level),
// which the all-Neumann problem leaves free; returns the mean removed.
inline Real remove_volume_mean(const PoissonOperator& op, const CellField& inv_diag, const CellField& x,
                               const ExecSpace& space = ExecSpace()) {
  const GridMetric g = op.metric;
  const IndexBox cells = op.cells;
  Sums<2> s;
  Kokkos::parallel_reduce(
      "pressure::solution_mean", policy(cells, space),
      KOKKOS_LAMBDA(int i, int j, int k, Sums<2>& acc) {
        if (inv_diag(i, j, k) > 0) {
          const Real v = g.volume(i, j, k);
          acc[0] += v * x(i, j, k);
          acc[1] += v;
        }
      },
      Kokkos::Sum<Sums<2>>(s));
  const Real mean = s[1] > 0 ? s[0] / s[1] : Real(0);
  Kokkos::parallel_for(
      "pressure::remove_mean", policy(cells, space), KOKKOS_LAMBDA(int i, int j, int k) {
        if (inv_diag(i, j, k) > 0) x(i, j, k) -= mean;
      });
  return mean;
}

}  // namespace plunge::kernels
