// The CG loop shared by Jacobi-PCG and MG-PCG (solver/conjugate_gradient.hpp), driven here by
// preconditioner policies of its own contract built from the unfused kernels of
// kernels/pressure_cg.hpp:
//  - M = I (plain CG) reaches the solution Jacobi-PCG reaches, on a Dirichlet problem at a 1000:1
//    density ratio and on an all-Neumann one (mean of b removed and reported, solution mean 0);
//  - an indefinite M (M = -I, r.z < 0) stops the loop at its first iteration with x untouched,
//    the guard that covers both solvers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <random>

#include "kernels/poisson.hpp"
#include "kernels/pressure_cg.hpp"
#include "kernels/reductions.hpp"
#include "solver/conjugate_gradient.hpp"
#include "solver/grid.hpp"
#include "solver/pressure_solver.hpp"
#include "tests/unit/grid_helpers.hpp"

using namespace plunge;
using namespace plunge::solver;

namespace {

// M = I: plain CG. z = r is never stored; the residual pass's Jacobi copy goes to q, which the
// next apply overwrites.
struct IdentityPreconditioner {
  void setup(const CgSystem& s) { kernels::poisson_inverse_diagonal(s.op, s.inv_diag, s.space); }
  kernels::Sums<3> residual(const CgSystem& s) {
    return kernels::cg_residual_jacobi(s.op, s.b, s.shift, s.x, s.inv_diag, s.r, s.q, s.space);
  }
  Real first_direction(const CgSystem& s) {
    kernels::fill(s.op.cells, s.p, 0, s.space);
    direction(s, 0);
    return precondition(s);
  }
  Real update(const CgSystem& s, Real alpha) {
    return kernels::cg_update(s.op.cells, alpha, s.p, s.q, s.x, s.r, s.space);
  }
  Real precondition(const CgSystem& s) { return kernels::dot(s.op.cells, s.r, s.r, s.space); }
  void direction(const CgSystem& s, Real beta) { kernels::cg_direction(s.op.cells, beta, s.r, s.p, s.space); }
};

// M = -I: indefinite, r.z = -r.r < 0.
struct NegatedIdentityPreconditioner : IdentityPreconditioner {
  Real first_direction(const CgSystem& s) { return -IdentityPreconditioner::first_direction(s); }
  Real precondition(const CgSystem& s) { return -IdentityPreconditioner::precondition(s); }
};

using plunge::testing::uniform_axis;

// [0, 1]^2 in (x, z), n x n cells, one cell in y.
Grid square_2d(int n) { return Grid(uniform_axis(0, 1, n), uniform_axis(0, 1.0 / n, 1), uniform_axis(0, 1, n)); }

// Water (1000) below z = 0.4, air (1) above.
CellField layered_density(const Grid& grid) {
  CellField rho = grid.make_cell_field("test::rho");
  auto h = Kokkos::create_mirror_view(rho);
  const std::vector<double>& z = grid.nodes(2);
  const int gh = Grid::ghosts;
  for (int i = 0; i < static_cast<int>(h.extent(0)); ++i)
    for (int j = 0; j < static_cast<int>(h.extent(1)); ++j)
      for (int k = 0; k < static_cast<int>(h.extent(2)); ++k) {
        const int m = std::min(std::max(k - gh, 0), static_cast<int>(z.size()) - 2);
        h(i, j, k) = 0.5 * (z[m] + z[m + 1]) < 0.4 ? 1000.0 : 1.0;
      }
  Kokkos::deep_copy(rho, h);
  return rho;
}

CellField random_rhs(const Grid& grid, unsigned seed, double mean) {
  CellField b = grid.make_cell_field("test::b");
  auto h = Kokkos::create_mirror_view(b);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-1, 1);
  for (size_t m = 0; m < h.size(); ++m) h.data()[m] = mean + dist(gen);
  Kokkos::deep_copy(b, h);
  return b;
}

CgSystem make_system(const Grid& grid, const kernels::PoissonOperator& op, const CellField& b, const CellField& x) {
  return CgSystem(op, b, x, grid.make_cell_field("test::inv_diag"), grid.make_cell_field("test::r"),
                  grid.make_cell_field("test::p"), grid.make_cell_field("test::q"));
}

// ||a - b||_2 / ||a||_2 over the interior, after removing each field's plain mean (the
// all-Neumann solutions are defined up to a constant; a no-op within rounding otherwise).
double relative_difference(const Grid& grid, const CellField& a, const CellField& b) {
  auto ha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a);
  auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b);
  const IndexBox c = grid.range(Range::interior);
  double ma = 0, mb = 0;
  for (int i = c.begin[0]; i < c.end[0]; ++i)
    for (int j = c.begin[1]; j < c.end[1]; ++j)
      for (int k = c.begin[2]; k < c.end[2]; ++k) {
        ma += ha(i, j, k);
        mb += hb(i, j, k);
      }
  ma /= c.size();
  mb /= c.size();
  double diff = 0, norm = 0;
  for (int i = c.begin[0]; i < c.end[0]; ++i)
    for (int j = c.begin[1]; j < c.end[1]; ++j)
      for (int k = c.begin[2]; k < c.end[2]; ++k) {
        const double u = ha(i, j, k) - ma, v = hb(i, j, k) - mb;
        diff += (u - v) * (u - v);
        norm += u * u;
      }
  return std::sqrt(diff / norm);
}

}  // namespace

// Both solves stop at ||b - A x|| <= 1e-12 ||b||; the error is at most cond(A) times that, and
// cond(A) of 32 x 32 cells at 1000:1 is below 1000 * (4 n^2 / pi^2) ~ 4e5, so 1e-6 bounds the
// difference with room to spare.
TEST(ConjugateGradient, PlainCgReachesTheJacobiPcgSolution) {
  const Grid grid = square_2d(32);
  const CellField rho = layered_density(grid);
  for (const bool neumann : {false, true}) {
    const std::array<bool, 6> sides = {false, false, false, false, false, !neumann};
    PoissonOperatorStorage storage;
    const kernels::PoissonOperator op = make_poisson_operator(grid, rho, FaceField{}, sides, storage);
    const CellField b = random_rhs(grid, neumann ? 12 : 11, neumann ? 0.25 : 0.0);

    CellField x_jacobi = grid.make_cell_field("test::x_jacobi");
    PressureSolver jacobi(grid);
    const PressureSolveStats sj = jacobi.solve(op, b, x_jacobi, 1e-12, 5000);

    CellField x_plain = grid.make_cell_field("test::x_plain");
    CgSystem s = make_system(grid, op, b, x_plain);
    IdentityPreconditioner identity;
    const PressureSolveStats sp = conjugate_gradient(s, identity, 1e-12, 5000);

    std::cout << (neumann ? "all-Neumann" : "Dirichlet top") << ": Jacobi-PCG " << sj.iterations
              << " iterations, plain CG " << sp.iterations << "\n";
    ASSERT_TRUE(sj.converged);
    ASSERT_TRUE(sp.converged);
    EXPECT_LE(sp.relative_residual, 1e-12);
    EXPECT_LT(relative_difference(grid, x_jacobi, x_plain), 1e-6);
    // The policy is what differs: D^-1 removes the 1000:1 scale, plain CG sees it (measured 199
    // against 2066 iterations, Dirichlet top).
    EXPECT_LT(2 * sj.iterations, sp.iterations);
    // The all-Neumann treatment is the loop's, whatever the preconditioner: the same mean of b
    // removed (the same reduction), and a zero volume mean left in x (exact for the uniform grid
    // up to the rounding of the sum).
    EXPECT_EQ(sp.rhs_mean_removed, sj.rhs_mean_removed);
    EXPECT_EQ(sp.rhs_removed_fraction, sj.rhs_removed_fraction);
    if (neumann) {
      EXPECT_GT(sp.rhs_mean_removed, 0.1);
      const double mean = kernels::remove_volume_mean(op, s.inv_diag, x_plain);  // what is left
      EXPECT_LT(std::abs(mean), 1e-12 * kernels::norm_max(grid.range(Range::interior), x_plain));
    } else {
      EXPECT_EQ(sp.rhs_mean_removed, 0.0);
    }
  }
}

TEST(ConjugateGradient, IndefinitePreconditionerStopsAtTheFirstIteration) {
  const Grid grid = square_2d(16);
  const CellField rho = layered_density(grid);
  const std::array<bool, 6> sides = {false, false, false, false, false, true};
  PoissonOperatorStorage storage;
  const kernels::PoissonOperator op = make_poisson_operator(grid, rho, FaceField{}, sides, storage);
  const CellField b = random_rhs(grid, 13, 0.0);
  CellField x = grid.make_cell_field("test::x");
  CgSystem s = make_system(grid, op, b, x);
  NegatedIdentityPreconditioner negated;
  std::vector<double> history;
  const PressureSolveStats st = conjugate_gradient(s, negated, 1e-8, 100, &history);
  EXPECT_EQ(st.iterations, 1);
  EXPECT_FALSE(st.converged);
  EXPECT_EQ(st.relative_residual, 1.0);  // x = 0 untouched: r = b
  EXPECT_EQ(kernels::norm_max(grid.range(Range::interior), x), 0.0);
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(history.back(), 1.0);
}
