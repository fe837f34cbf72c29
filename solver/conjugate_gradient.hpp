// The preconditioned conjugate-gradient loop of the pressure correction A p' = b
// (kernels/poisson.hpp), shared by the Jacobi-PCG of solver/pressure_solver.cpp and the MG-PCG of
// solver/multigrid.cpp. A is symmetric positive (semi-)definite and M ~ A^-1 symmetric positive
// definite on the consistent subspace, so CG minimises the A-norm of the error over the Krylov
// space of M A. What the two solvers share lives here once:
//  - the all-Neumann case (no Dirichlet side: A singular, the constants its null space): the
//    mean of b over the unknowns is removed and reported, the solution's volume-weighted mean
//    removed at the end (solver/pressure_solver.hpp says why);
//  - b = 0 on the unknowns gives x = 0;
//  - the stop on the true residual ||b - A x||_2 <= rel_tol ||b||_2: when the recursively updated
//    residual falls below the tolerance it is recomputed from x, and CG restarts from it when the
//    recursion had drifted;
//  - the statistics and the fenced timing.
// The preconditioner is a policy, so each solver keeps its fused kernels: Jacobi forms
// z = D^-1 r inside the residual and update passes (kernels/pressure_cg.hpp), a V-cycle needs z
// stored. A Preconditioner provides, all on the CgSystem it is given:
//   void setup(s)                    before anything else, timed: s.inv_diag (1 / A_PP on the
//                                    unknowns, 0 on cells with no open face) and M for s.op
//   Sums<3> residual(s)              r = (b - shift) - A x on the unknowns, 0 elsewhere; returns
//                                    {(b - shift).(b - shift), r.r, anything} over the unknowns
//   Real first_direction(s)          right after residual(s): p = z = M r; returns r.z
//   Real update(s, alpha)            x += alpha p, r -= alpha q; returns r.r
//   Real precondition(s)             right after update(s, alpha): z = M r; returns r.z
//   void direction(s, beta)          p = z + beta p
// with z projected onto zero mean over the unknowns where M does not keep it there (s.singular).
#pragma once

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "kernels/pressure_cg.hpp"
#include "solver/pressure_solver.hpp"

namespace plunge::solver {

// What the CG loop and its preconditioner work on: op x = b - shift on the unknowns.
struct CgSystem {
  // The system and the solver's work fields (each of the operator's extents), referenced, not copied.
  CgSystem(const kernels::PoissonOperator& op_, const CellField& b_, const CellField& x_, const CellField& inv_diag_,
           const CellField& r_, const CellField& p_, const CellField& q_)
      : op(op_), b(b_), x(x_), inv_diag(inv_diag_), r(r_), p(p_), q(q_) {}

  kernels::PoissonOperator op;
  CellField b, x;           // the right-hand side as given, the iterate (initial guess in)
  CellField inv_diag;       // 1 / A_PP on the unknowns, 0 elsewhere (Preconditioner::setup)
  CellField r, p, q;        // residual, direction, A p
  bool singular = false;    // no Dirichlet side: A has the constants as null space
  Real shift = 0;           // singular: the mean of b over the unknowns, removed from b
  Real unknowns = 0;        // singular: the number of unknowns
  ExecSpace space;
};

// Throws std::invalid_argument, naming `where`, on a tolerance that is negative or not finite
// or a negative iteration limit.
void check_cg_limits(const char* where, double rel_tol, int max_iter);

// Throws std::invalid_argument, naming `where` and `name`, unless v has the extents ext.
void require_cell_extents(const char* where, const char* name, const View3& v, const int (&ext)[3]);

// "(n0, n1, n2)", the extents of v, for error messages.
std::string extents_string(const View3& v);

// Solves s.op s.x = s.b to rel_tol or max_iter iterations with preconditioner m (the contract of
// PressureSolver::solve). The arguments are checked by the caller. `history`, when given,
// receives ||r_k||_2 / ||b||_2 for k = 0 (the initial guess) .. the iterations: the recursively
// updated residual, except where it was confirmed on the true residual (the last entry).
template <class Preconditioner>
PressureSolveStats conjugate_gradient(CgSystem& s, Preconditioner& m, double rel_tol, int max_iter,
                                      std::vector<double>* history = nullptr) {
  const ExecSpace space = s.space;
  space.fence();
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&t0]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  m.setup(s);
  PressureSolveStats stats;
  if (history) history->clear();

  s.singular = !s.op.any_dirichlet();
  s.shift = 0;
  s.unknowns = 0;
  if (s.singular) {
    const kernels::Sums<2> u = kernels::unknowns_sum(s.op.cells, s.inv_diag, s.b, space);
    s.unknowns = u[1];
    if (u[1] > 0) s.shift = u[0] / u[1];
    stats.rhs_mean_removed = s.shift;
  }
  kernels::Sums<3> res = m.residual(s);
  const Real bb = res[0];
  Real rr = res[1];
  if (s.singular) {
    const Real removed2 = s.unknowns * s.shift * s.shift;  // ||b||^2 = ||b - mean||^2 + n mean^2
    stats.rhs_removed_fraction = bb + removed2 > 0 ? std::sqrt(removed2 / (bb + removed2)) : 0.0;
  }
  if (bb == 0) {  // b = 0 on the unknowns: x = 0 is the solution
    kernels::fill(s.op.cells, s.x, 0, space);
    space.fence();
    if (history) history->push_back(0);
    stats.converged = true;
    stats.seconds = elapsed();
    return stats;
  }
  if (history) history->push_back(std::sqrt(rr / bb));

  const Real tol2 = rel_tol * rel_tol * bb;
  bool converged = rr <= tol2;
  bool residual_is_true = true;  // r holds b - A x, not the recursively updated residual
  Real rz = 0;
  if (!converged && max_iter > 0) rz = m.first_direction(s);
  int it = 0;
  while (!converged && it < max_iter) {
    const Real pq = kernels::poisson_apply_dot(s.op, s.p, s.q, space);
    ++it;
    if (!(pq > 0) || !(rz > 0)) break;  // p in the null space, M lost definiteness, or NaN
    const Real alpha = rz / pq;
    rr = m.update(s, alpha);
    residual_is_true = false;
    if (history) history->push_back(std::sqrt(rr / bb));
    if (!std::isfinite(rr)) break;
    if (rr <= tol2) {
      // Confirm on the true residual; if the recursive one drifted below it, restart from it.
      res = m.residual(s);
      rr = res[1];
      residual_is_true = true;
      if (history) history->back() = std::sqrt(rr / bb);
      converged = rr <= tol2;
      if (converged || it >= max_iter) break;
      rz = m.first_direction(s);
      continue;
    }
    if (it >= max_iter) break;  // no direction needed: saves a V-cycle
    const Real rz_new = m.precondition(s);
    const Real beta = rz_new / rz;
    rz = rz_new;
    m.direction(s, beta);
  }
  if (!residual_is_true) {
    res = m.residual(s);
    rr = res[1];
    converged = rr <= tol2;
  }
  if (history) {
    // One entry per iteration after the initial one, the last the true residual (a breakdown
    // before the update leaves one missing).
    if (static_cast<int>(history->size()) < it + 1)
      history->push_back(std::sqrt(rr / bb));
    else
      history->back() = std::sqrt(rr / bb);
  }
  if (s.singular) kernels::remove_volume_mean(s.op, s.inv_diag, s.x, space);
  space.fence();

  stats.iterations = it;
  stats.relative_residual = std::sqrt(rr / bb);
  stats.converged = converged;
  stats.seconds = elapsed();
  return stats;
}

// Jacobi: M = D^-1, fused into CG's passes (kernels/pressure_cg.hpp): the residual pass forms
// the first direction p = D^-1 r and the update pass returns r.D^-1 r with r.r, so one iteration
// is three passes over the arrays and z is never stored.
struct JacobiPreconditioner {
  Real rz = 0;  // r.D^-1 r of the current r, from the pass that formed r

  void setup(const CgSystem& s) { kernels::poisson_inverse_diagonal(s.op, s.inv_diag, s.space); }
  kernels::Sums<3> residual(const CgSystem& s) {
    const kernels::Sums<3> res = kernels::cg_residual_jacobi(s.op, s.b, s.shift, s.x, s.inv_diag, s.r, s.p, s.space);
    rz = res[2];
    return res;
  }
  Real first_direction(const CgSystem&) const { return rz; }  // residual() left p = D^-1 r
  Real update(const CgSystem& s, Real alpha) {
    const kernels::Sums<2> u = kernels::cg_update_jacobi(s.op.cells, alpha, s.p, s.q, s.inv_diag, s.x, s.r, s.space);
    rz = u[1];
    return u[0];
  }
  Real precondition(const CgSystem&) const { return rz; }  // update() summed r.D^-1 r
  void direction(const CgSystem& s, Real beta) const {
    kernels::cg_direction_jacobi(s.op.cells, beta, s.r, s.inv_diag, s.p, s.space);
  }
};

}  // namespace plunge::solver
