// Long validations of MG-PCG (solver/multigrid.hpp), beyond the CI sizes of
// tests/unit/test_multigrid.cpp (ctest label `long`; run with `bash scripts/test.sh -L long`, or
// `OMP_NUM_THREADS=2 build/tests/plunge_long_tests --gtest_filter='MultigridLong*'`):
//  - at density ratio 1000 with a bubble and a drop, at most 20 iterations to 1e-8 at 512^2,
//    1024^2 and 2048^2 in 2D and 32^3, 64^3 and 128^3 in 3D, growing by at most 1.3x per grid
//    doubling; at most 20 at counts that are not powers of two (uneven coarse aggregates);
//  - Jacobi-PCG and MG-PCG at 128^3 and 1000:1: MG-PCG is faster by the goal (>= 10x;
//    the ratio of two times taken in the same run).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <vector>

#include "kernels/pressure_cg.hpp"
#include "solver/grid.hpp"
#include "solver/multigrid.hpp"
#include "solver/pressure_solver.hpp"
#include "tests/unit/grid_helpers.hpp"

using namespace plunge;
using namespace plunge::solver;

namespace {

constexpr int g = Grid::ghosts;

using plunge::testing::uniform_axis;

Grid square_2d(int n) { return Grid(uniform_axis(0, 1, n), uniform_axis(0, 1.0 / n, 1), uniform_axis(0, 1, n)); }
Grid cube_3d(int n) { return Grid(uniform_axis(0, 1, n), uniform_axis(0, 1, n), uniform_axis(0, 1, n)); }

double width(const Grid& grid, int d, int m) { return grid.nodes(d)[m - g + 1] - grid.nodes(d)[m - g]; }

// The scene of tests/unit/test_multigrid.cpp: pool below z = 0.5, a drop and a bubble (circles
// of radius 0.1 in 2D, spheres of radius 0.12 in 3D), 4 samples per axis per cell.
CellField scene_density(const Grid& grid, double rho_water, double rho_air) {
  CellField rho = grid.make_cell_field("test::rho");
  auto h = Kokkos::create_mirror_view(rho);
  const bool three_d = !grid.is_2d();
  const int s = 4, sy = three_d ? s : 1;
  const IndexBox c = grid.range(Range::interior);
  for (int i = c.begin[0]; i < c.end[0]; ++i)
    for (int j = c.begin[1]; j < c.end[1]; ++j)
      for (int k = c.begin[2]; k < c.end[2]; ++k) {
        int water = 0;
        for (int a = 0; a < s; ++a)
          for (int b = 0; b < sy; ++b)
            for (int e = 0; e < s; ++e) {
              const double x = grid.nodes(0)[i - g] + (a + 0.5) / s * width(grid, 0, i);
              const double y = grid.nodes(1)[j - g] + (b + 0.5) / sy * width(grid, 1, j);
              const double z = grid.nodes(2)[k - g] + (e + 0.5) / s * width(grid, 2, k);
              bool w = z < 0.5;
              if (three_d) {
                if (std::hypot(x - 0.3, y - 0.4, z - 0.75) < 0.12) w = true;
                if (std::hypot(x - 0.7, y - 0.6, z - 0.25) < 0.12) w = false;
              } else {
                if (std::hypot(x - 0.3, z - 0.75) < 0.1) w = true;
                if (std::hypot(x - 0.7, z - 0.25) < 0.1) w = false;
              }
              water += w;
            }
        const double alpha = static_cast<double>(water) / (s * sy * s);
        h(i, j, k) = rho_water * alpha + rho_air * (1 - alpha);
      }
  Kokkos::deep_copy(rho, h);
  return rho;
}

// b = -(net outflow) of a random u* in [-1, 1], zero through the walls (the Neumann sides).
CellField random_rhs(const Grid& grid, const std::array<bool, 6>& dirichlet, unsigned seed) {
  const IndexBox c = grid.range(Range::interior);
  const int n0 = grid.padded_cells(0) + 1, n1 = grid.padded_cells(1) + 1, n2 = grid.padded_cells(2) + 1;
  std::vector<double> flux[3];
  for (auto& f : flux) f.assign(static_cast<size_t>(n0) * n1 * n2, 0.0);
  auto at = [&](int i, int j, int k) { return (static_cast<size_t>(i) * n1 + j) * n2 + k; };
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-1, 1);
  for (int d = 0; d < 3; ++d)
    for (int i = c.begin[0]; i < c.end[0] + (d == 0); ++i)
      for (int j = c.begin[1]; j < c.end[1] + (d == 1); ++j)
        for (int k = c.begin[2]; k < c.end[2] + (d == 2); ++k) {
          const int p[3] = {i, j, k};
          const bool wall = (p[d] == c.begin[d] && !dirichlet[2 * d]) || (p[d] == c.end[d] && !dirichlet[2 * d + 1]);
          const double area = width(grid, (d + 1) % 3, p[(d + 1) % 3]) * width(grid, (d + 2) % 3, p[(d + 2) % 3]);
          flux[d][at(i, j, k)] = wall ? 0.0 : area * dist(gen);
        }
  CellField b = grid.make_cell_field("test::b");
  auto hb = Kokkos::create_mirror_view(b);
  for (int i = c.begin[0]; i < c.end[0]; ++i)
    for (int j = c.begin[1]; j < c.end[1]; ++j)
      for (int k = c.begin[2]; k < c.end[2]; ++k)
        hb(i, j, k) = -(flux[0][at(i + 1, j, k)] - flux[0][at(i, j, k)] + flux[1][at(i, j + 1, k)] -
                        flux[1][at(i, j, k)] + flux[2][at(i, j, k + 1)] - flux[2][at(i, j, k)]);
  Kokkos::deep_copy(b, hb);
  return b;
}

}  // namespace

TEST(MultigridLong, IterationsStayFlatAtLargeGrids) {
  // Thresholds (issue 5), set before the run: at most 20 iterations to 1e-8 at density ratio
  // 1000, growing by at most 1.3x per doubling of the cells per axis.
  std::ostringstream table;
  table << "MG-PCG iterations to 1e-8, pool + drop + bubble, 1000:1\n"
        << "  dim      n  boundary   iterations  seconds  setup s\n";
  for (int dim : {2, 3}) {
    const std::vector<int> sizes = dim == 2 ? std::vector<int>{512, 1024, 2048} : std::vector<int>{32, 64, 128};
    for (int closed = 0; closed < 2; ++closed) {
      int previous = 0;
      for (int n : sizes) {
        const Grid grid = dim == 2 ? square_2d(n) : cube_3d(n);
        const std::array<bool, 6> sides = {false, false, false, false, false, !closed};
        CellField rho = scene_density(grid, 1000.0, 1.0);
        PoissonOperatorStorage storage;
        const auto op = make_poisson_operator(grid, rho, FaceField{}, sides, storage);
        const CellField b = random_rhs(grid, sides, 11);
        CellField x = grid.make_cell_field("test::x");
        MultigridPcg mg(grid);
        const PressureSolveStats s = mg.solve(op, b, x, 1e-8, 100);
        table << std::setw(5) << dim << std::setw(7) << n << "  " << std::setw(10) << std::left
              << (closed ? "closed" : "open top") << std::right << std::setw(11) << s.iterations << std::fixed
              << std::setprecision(3) << std::setw(9) << s.seconds << std::setw(9) << mg.last_setup_seconds() << "\n"
              << std::defaultfloat;
        EXPECT_TRUE(s.converged) << dim << "D n " << n;
        EXPECT_LE(s.iterations, 20) << dim << "D n " << n << " closed " << closed;
        if (previous > 0) {
          EXPECT_LE(s.iterations, 1.3 * previous) << dim << "D n " << n << " closed " << closed;
        }
        previous = s.iterations;
        RecordProperty("iterations_" + std::to_string(dim) + "d_n" + std::to_string(n) + (closed ? "_closed" : "_open"),
                       s.iterations);
      }
    }
  }
  std::cout << table.str();
}

TEST(MultigridLong, IterationsAtCountsThatAreNotPowersOfTwo) {
  // Threshold, set before the run: at most 20 iterations to 1e-8 at 1000:1 (the bound) on
  // grids whose counts become odd on coarse levels (uneven aggregates). Counts vary between
  // sizes here (docs/multigrid.md: 8-13) because the pool's surface and the drop's and bubble's
  // walls fall inside coarse cells on some levels and not on others, so no growth bound.
  std::ostringstream table;
  table << "MG-PCG iterations to 1e-8, pool + drop + bubble, 1000:1, open top\n  dim      n  iterations\n";
  for (int dim : {2, 3}) {
    const std::vector<int> sizes = dim == 2 ? std::vector<int>{300, 750, 1000} : std::vector<int>{80, 96, 112, 160};
    for (int n : sizes) {
      const Grid grid = dim == 2 ? square_2d(n) : cube_3d(n);
      const std::array<bool, 6> sides = {false, false, false, false, false, true};
      CellField rho = scene_density(grid, 1000.0, 1.0);
      PoissonOperatorStorage storage;
      const auto op = make_poisson_operator(grid, rho, FaceField{}, sides, storage);
      const CellField b = random_rhs(grid, sides, 17);
      CellField x = grid.make_cell_field("test::x");
      MultigridPcg mg(grid);
      const PressureSolveStats s = mg.solve(op, b, x, 1e-8, 100);
      table << std::setw(5) << dim << std::setw(7) << n << std::setw(12) << s.iterations << "\n";
      EXPECT_TRUE(s.converged) << dim << "D n " << n;
      EXPECT_LE(s.iterations, 20) << dim << "D n " << n;
    }
  }
  std::cout << table.str();
}

TEST(MultigridLong, FasterThanJacobiPcgAt128Cubed) {
  // Threshold (issue 5's goal), set before the run: at 128^3 and 1000:1 (open top), both solvers
  // from x = 0 to 1e-8, Jacobi-PCG time / MG-PCG time >= 10, the two times taken in the same run
  // (MG-PCG's includes its setup). Their agreement is tested at 1e-12 in the unit suite.
  const Grid grid = cube_3d(128);
  const std::array<bool, 6> sides = {false, false, false, false, false, true};
  CellField rho = scene_density(grid, 1000.0, 1.0);
  PoissonOperatorStorage storage;
  const auto op = make_poisson_operator(grid, rho, FaceField{}, sides, storage);
  const CellField b = random_rhs(grid, sides, 13);
  CellField xj = grid.make_cell_field("test::xj"), xm = grid.make_cell_field("test::xm");
  PressureSolver jacobi(grid);
  MultigridPcg mg(grid);
  const PressureSolveStats sm = mg.solve(op, b, xm, 1e-8, 100);
  const PressureSolveStats sj = jacobi.solve(op, b, xj, 1e-8, 20000);
  ASSERT_TRUE(sj.converged);
  ASSERT_TRUE(sm.converged);
  const double speedup = sj.seconds / sm.seconds;
  std::cout << "128^3, 1000:1: Jacobi-PCG " << sj.iterations << " iterations in " << sj.seconds << " s, MG-PCG "
            << sm.iterations << " in " << sm.seconds << " s (setup " << mg.last_setup_seconds() << " s): speed-up "
            << speedup << "\n";
  RecordProperty("jacobi_iterations", sj.iterations);
  RecordProperty("mg_iterations", sm.iterations);
  RecordProperty("speedup", std::to_string(speedup));
  EXPECT_GE(speedup, 10.0);
}
