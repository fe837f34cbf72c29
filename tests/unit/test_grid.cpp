#include "solver/grid.hpp"
#include "tests/unit/grid_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace plunge;
using namespace plunge::solver;

using plunge::testing::uniform_axis;

namespace {
AxisSpec zoned() {
  AxisSpec a;
  a.lo = -1.0;
  a.hi = 2.0;
  a.zones = {{-0.1, 0.1, 0.005}, {1.0, 1.2, 0.01}};
  a.stretch_ratio = 1.1;
  a.max_spacing = 0.08;
  return a;
}
}  // namespace

TEST(Grid, UniformAxisSpacingsSumToDomain) {
  auto nodes = build_axis_nodes(uniform_axis(-0.5, 1.5, 40));
  ASSERT_EQ(nodes.size(), 41u);
  double sum = 0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    EXPECT_NEAR(nodes[i] - nodes[i - 1], 0.05, 1e-14);
    sum += nodes[i] - nodes[i - 1];
  }
  EXPECT_NEAR(sum, 2.0, 1e-13);
  EXPECT_EQ(nodes.front(), -0.5);
  EXPECT_EQ(nodes.back(), 1.5);
}

TEST(Grid, ZonedAxisRespectsZoneSpacingAndStretchBound) {
  const AxisSpec a = zoned();
  auto nodes = build_axis_nodes(a);
  double sum = 0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    const double h = nodes[i] - nodes[i - 1];
    ASSERT_GT(h, 0);
    sum += h;
    const double mid = 0.5 * (nodes[i] + nodes[i - 1]);
    // Inside a zone the spacing is at most the zone's (the cell count is rounded up, so it is
    // smaller by less than one cell over the whole axis, well under 5% here).
    for (const auto& z : a.zones)
      if (mid > z.lo && mid < z.hi) {
        EXPECT_LE(h, z.spacing * (1 + 1e-9));
        EXPECT_GE(h, z.spacing * 0.95);
      }
    EXPECT_LE(h, a.max_spacing * (1 + 1e-9));
    if (i >= 2) {
      const double prev = nodes[i - 1] - nodes[i - 2];
      const double ratio = std::max(h / prev, prev / h);
      // The bound of the case file, up to the fine-table interpolation error (1e-6).
      EXPECT_LE(ratio, a.stretch_ratio * (1 + 1e-6)) << "at node " << i;
    }
  }
  EXPECT_NEAR(sum, a.hi - a.lo, 1e-12);
  EXPECT_EQ(nodes.back(), a.hi);
}

TEST(Grid, BadAxisSpecsAreRejected) {
  AxisSpec a = uniform_axis(1.0, 0.0, 10);
  EXPECT_THROW(build_axis_nodes(a, "x"), std::invalid_argument);
  AxisSpec b = zoned();
  b.zones[0].lo = -5;  // outside the domain
  EXPECT_THROW(build_axis_nodes(b, "x"), std::invalid_argument);
  AxisSpec c = zoned();
  c.stretch_ratio = 3;
  EXPECT_THROW(build_axis_nodes(c, "x"), std::invalid_argument);
}

TEST(Grid, MetricViewsHoldCentresWidthsAndMirroredGhosts) {
  Grid grid(zoned(), uniform_axis(0, 0.01, 1), uniform_axis(0, 1, 8));
  EXPECT_TRUE(grid.is_2d());
  const int g = Grid::ghosts;
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.metric().width[0]);
  auto c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.metric().centre[0]);
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.metric().face[0]);
  const int n = grid.cells(0);
  double sum = 0;
  for (int i = g; i < g + n; ++i) {
    sum += w(i);
    EXPECT_DOUBLE_EQ(c(i), 0.5 * (f(i) + f(i + 1)));
  }
  EXPECT_NEAR(sum, 3.0, 1e-12);
  for (int m = 0; m < g; ++m) {
    EXPECT_NEAR(w(g - 1 - m), w(g + m), 1e-14);
    EXPECT_NEAR(w(g + n + m), w(g + n - 1 - m), 1e-14);
  }
}

// Not in an anonymous namespace: nvcc rejects an extended __host__ __device__ lambda (KOKKOS_LAMBDA)
// in a function with internal linkage.
namespace plunge::test {
long count_points(const IndexBox& box) {
  long count = 0;
  Kokkos::parallel_reduce(
      "test::count", policy(box), KOKKOS_LAMBDA(int, int, int, long& acc) { acc += 1; }, count);
  return count;
}
}  // namespace plunge::test
using plunge::test::count_points;

TEST(Grid, NamedIndexRangesCoverTheirBoxes) {
  Grid grid(uniform_axis(0, 1, 7), uniform_axis(0, 1, 5), uniform_axis(0, 1, 3));
  const int g = Grid::ghosts;
  EXPECT_EQ(count_points(grid.range(Range::interior)), 7L * 5 * 3);
  EXPECT_EQ(count_points(grid.range(Range::with_ghosts)), long(7 + 2 * g) * (5 + 2 * g) * (3 + 2 * g));
  EXPECT_EQ(count_points(grid.faces(0)), 8L * 5 * 3);
  EXPECT_EQ(count_points(grid.faces(1)), 7L * 6 * 3);
  EXPECT_EQ(count_points(grid.faces(2)), 7L * 5 * 4);
  const IndexBox in = grid.range(Range::interior);
  EXPECT_EQ(in.begin[0], g);
  EXPECT_EQ(in.end[2], g + 3);
  auto u = grid.make_face_field("test::u");
  EXPECT_EQ(u.x.extent(0), size_t(7 + 2 * g + 1));
  EXPECT_EQ(u.y.extent(1), size_t(5 + 2 * g + 1));
  EXPECT_EQ(u.z.extent(2), size_t(3 + 2 * g + 1));
}
