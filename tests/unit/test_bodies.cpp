// Body geometry and cut cells (bodies/geometry.hpp, cut_cells.hpp, stl_surface.hpp): the device
// SDF against host formulas, the fractions against exact areas and volumes, the apertures
// against the divergence theorem, and the STL reader.
#include "bodies/cut_cells.hpp"
#include "bodies/geometry.hpp"
#include "bodies/stl_surface.hpp"
#include "solver/grid.hpp"
#include "tests/unit/grid_helpers.hpp"
#include "tests/unit/half_plane.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace plunge;
using namespace plunge::bodies;
using plunge::solver::AxisSpec;
using plunge::solver::Grid;

namespace fs = std::filesystem;

using plunge::testing::uniform_axis;

namespace {

constexpr double pi = 3.14159265358979323846;

AxisSpec zoned(double lo, double hi, double zlo, double zhi, double h) {
  AxisSpec a;
  a.lo = lo;
  a.hi = hi;
  a.zones = {{zlo, zhi, h}};
  a.stretch_ratio = 1.1;
  return a;
}

// A 2D grid (one cell in y) with a uniform zone of spacing h around the bodies.
Grid section_grid(double h) {
  return Grid(zoned(-0.6, 0.6, -0.46, 0.4, h), uniform_axis(0, 0.05, 1), zoned(-0.2, 0.4, -0.03, 0.27, h));
}

BodyShape shape_of(const Primitive& p, const RigidTransform& placement = {}) {
  BodyShape s;
  s.add(p);
  s.placement = placement;
  return s;
}

struct Cut {
  CutCellGeometry geo;
  CellField fraction;
  FaceField aperture;
};

Cut run_cut(const Grid& grid, const BodyShape& shape, int subdivisions) {
  Cut c;
  c.fraction = grid.make_cell_field("test::fluid_fraction");
  c.aperture = grid.make_face_field("test::aperture");
  CutCellOptions opt;
  opt.subdivisions = subdivisions;
  c.geo = compute_cut_cells(grid.metric(), shape, c.fraction, c.aperture, opt);
  return c;
}

double span(const Grid& grid) { return grid.extent(1); }

// The divergence theorem cell by cell: S from the apertures against the listed S of the cut
// polygons (a cell off the list must have S = 0), the fractions' bounds, and the faces of solid
// and uncut fluid cells. Returns the largest mismatch relative to the cell's largest face area.
struct Consistency {
  double worst_mismatch = 0;
  long bad_fraction = 0, bad_faces = 0;
  double total[3] = {0, 0, 0}, total_abs = 0;
};

Consistency check_consistency(const Grid& grid, const Cut& c) {
  Consistency out;
  auto f = Kokkos::create_mirror_view_and_copy(HostSpace(), c.fraction);
  auto ax = Kokkos::create_mirror_view_and_copy(HostSpace(), c.aperture.x);
  auto ay = Kokkos::create_mirror_view_and_copy(HostSpace(), c.aperture.y);
  auto az = Kokkos::create_mirror_view_and_copy(HostSpace(), c.aperture.z);
  auto index = Kokkos::create_mirror_view_and_copy(HostSpace(), c.geo.surface_index);
  auto sv = Kokkos::create_mirror_view_and_copy(HostSpace(), c.geo.surface.area_vector);
  auto w0 = Kokkos::create_mirror_view_and_copy(HostSpace(), grid.metric().width[0]);
  auto w1 = Kokkos::create_mirror_view_and_copy(HostSpace(), grid.metric().width[1]);
  auto w2 = Kokkos::create_mirror_view_and_copy(HostSpace(), grid.metric().width[2]);
  const IndexBox b = grid.range(solver::Range::interior);
  for (int i = b.begin[0]; i < b.end[0]; ++i)
    for (int j = b.begin[1]; j < b.end[1]; ++j)
      for (int k = b.begin[2]; k < b.end[2]; ++k) {
        const double s[3] = {(ax(i + 1, j, k) - ax(i, j, k)) * w1(j) * w2(k),
                             (ay(i, j + 1, k) - ay(i, j, k)) * w0(i) * w2(k),
                             (az(i, j, k + 1) - az(i, j, k)) * w0(i) * w1(j)};
        const double scale = std::max({w1(j) * w2(k), w0(i) * w2(k), w0(i) * w1(j)});
        const int m = index(i, j, k);
        double mismatch = 0;
        for (int e = 0; e < 3; ++e) {
          const double listed = m >= 0 ? sv(m, e) : 0.0;
          mismatch = std::max(mismatch, std::abs(s[e] - listed) / scale);
          out.total[e] += listed;
          out.total_abs += std::abs(listed);
        }
        out.worst_mismatch = std::max(out.worst_mismatch, mismatch);
        const double fr = f(i, j, k);
        if (!(fr >= 0 && fr <= 1)) ++out.bad_fraction;
        const double faces[6] = {ax(i, j, k), ax(i + 1, j, k), ay(i, j, k), ay(i, j + 1, k), az(i, j, k), az(i, j, k + 1)};
        for (double a : faces) {
          if (!(a >= 0 && a <= 1)) ++out.bad_faces;
          if (fr == 0 && a != 0) ++out.bad_faces;
          if (fr == 1 && m < 0 && a != 1) ++out.bad_faces;
        }
      }
  return out;
}

// Host reference for the symmetric wedge of section (keel K, half-width c, height h): the
// distance to its three sides, negative inside; written independently of geometry.hpp.
double segment_distance(double px, double pz, double ax, double az, double bx, double bz) {
  const double ex = bx - ax, ez = bz - az;
  double t = ((px - ax) * ex + (pz - az) * ez) / (ex * ex + ez * ez);
  t = std::min(1.0, std::max(0.0, t));
  return std::hypot(px - ax - t * ex, pz - az - t * ez);
}
double host_wedge_sdf(double x, double z, double kx, double kz, double c, double beta) {
  const double h = c * std::tan(beta);
  const double d = std::min({segment_distance(x, z, kx, kz, kx + c, kz + h), segment_distance(x, z, kx, kz, kx - c, kz + h),
                             segment_distance(x, z, kx - c, kz + h, kx + c, kz + h)});
  const bool inside = z - kz >= std::abs(x - kx) * std::tan(beta) && z - kz <= h;
  return inside ? -d : d;
}

// Bound on the area a piecewise-linear reconstruction misplaces at a polygon vertex of interior
// angle theta on sub-cells of size hs: the body's tip where it is thinner than two sub-cells,
// of length hs / tan(theta / 2) along the bisector, is all that can be lost or gained, an area of
// at most 2 hs^2 / tan(theta / 2); flanks away from the vertices are reconstructed exactly.
double vertex_area_bound(double theta, double hs) { return 2 * hs * hs / std::tan(theta / 2); }
double vertex_length_bound(double theta, double hs) { return 4 * hs / std::tan(theta / 2); }

}  // namespace

TEST(Bodies, WedgeVolumeAndApertures) {
  const double h = 0.01, beta = 30 * pi / 180, c = 0.3;
  const Grid grid = section_grid(h);
  // The keel off the grid nodes, so that no vertex sits on a lattice point.
  const double kx = 0.00317, kz = 0.00213;
  const BodyShape wedge = shape_of(make_wedge(30, c), RigidTransform::translation_by(kx, 0, kz));

  // Parity of the device SDF with the host formula at random points of the section.
  const int npts = 2000;
  PointView pts("test::points", npts);
  View1 phi("test::phi", npts);
  auto hp = Kokkos::create_mirror_view(pts);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> ux(-0.6, 0.6), uz(-0.2, 0.4), uy(0, 0.05);
  for (int m = 0; m < npts; ++m) {
    hp(m, 0) = ux(gen);
    hp(m, 1) = uy(gen);
    hp(m, 2) = uz(gen);
  }
  Kokkos::deep_copy(pts, hp);
  evaluate_sdf(wedge, pts, phi);
  auto hphi = Kokkos::create_mirror_view_and_copy(HostSpace(), phi);
  double worst = 0;
  for (int m = 0; m < npts; ++m)
    worst = std::max(worst, std::abs(hphi(m) - host_wedge_sdf(hp(m, 0), hp(m, 2), kx, kz, c, beta)));
  // Same distances by different formulas: round-off of O(1e-16) on O(1) values.
  EXPECT_LT(worst, 1e-13);

  // Area of the section: exact c^2 tan(beta); the error comes from the three vertices only
  // (keel 180 - 2 beta, chines beta), within the bound above on sub-cells h / s.
  const int s = 2;
  const Cut w = run_cut(grid, wedge, s);
  const double exact_area = c * c * std::tan(beta);
  const double area = w.geo.body_volume / span(grid);
  const double hs = h / s;
  const double area_bound = vertex_area_bound(pi - 2 * beta, hs) + 2 * vertex_area_bound(beta, hs);
  std::printf("wedge area %.8f exact %.8f: error %.2e (relative %.2e), bound %.2e\n", area, exact_area,
              area - exact_area, (area - exact_area) / exact_area, area_bound);
  EXPECT_LT(std::abs(area - exact_area), area_bound);
  // Wetted perimeter (flanks and deck) from the embedded surface's areas.
  const double exact_perimeter = 2 * c / std::cos(beta) + 2 * c;
  const double perimeter = w.geo.surface_area / span(grid);
  const double length_bound = vertex_length_bound(pi - 2 * beta, hs) + 2 * vertex_length_bound(beta, hs);
  std::printf("wedge perimeter %.6f exact %.6f: error %.2e, bound %.2e\n", perimeter, exact_perimeter,
              perimeter - exact_perimeter, length_bound);
  EXPECT_LT(std::abs(perimeter - exact_perimeter), length_bound);

  // Apertures against the cut polygons, cell by cell: the same reconstruction, so round-off only.
  const Consistency k = check_consistency(grid, w);
  EXPECT_LT(k.worst_mismatch, 1e-12);
  EXPECT_EQ(k.bad_fraction, 0);
  EXPECT_EQ(k.bad_faces, 0);
  // A closed embedded surface: sum of n A over all cut cells is zero (to round-off), and a 2D
  // body has no y component.
  for (int e = 0; e < 3; ++e) EXPECT_LT(std::abs(w.geo.total_area_vector[e]), 1e-13 * k.total_abs) << "axis " << e;
  EXPECT_GT(w.geo.surface.size, 0);
  EXPECT_GT(w.geo.cut_cells, 0);

  // The asymmetric wedge of section 3.2.1 (beta_L = 20, beta_R = 40, h = 0.15 m): area
  // h^2 (cot bL + cot bR) / 2.
  const double bl = 20 * pi / 180, br = 40 * pi / 180, height = 0.15;
  const AsymmetricWedgeDimensions dims = asymmetric_wedge_dimensions(20, 40, height);
  EXPECT_NEAR(dims.vertex_angle_deg, 120, 1e-12);
  EXPECT_NEAR(dims.left_width, height / std::tan(bl), 1e-15);
  const BodyShape asym = shape_of(make_asymmetric_wedge(20, 40, height), RigidTransform::translation_by(kx, 0, kz));
  const Cut a = run_cut(grid, asym, s);
  const double exact_asym = 0.5 * height * height * (1 / std::tan(bl) + 1 / std::tan(br));
  const double asym_area = a.geo.body_volume / span(grid);
  const double asym_bound = vertex_area_bound(pi - bl - br, hs) + vertex_area_bound(bl, hs) + vertex_area_bound(br, hs);
  std::printf("asymmetric wedge area %.8f exact %.8f: error %.2e, bound %.2e\n", asym_area, exact_asym,
              asym_area - exact_asym, asym_bound);
  EXPECT_LT(std::abs(asym_area - exact_asym), asym_bound);
  EXPECT_LT(check_consistency(grid, a).worst_mismatch, 1e-12);

  EXPECT_THROW(make_wedge(95, 0.3), std::invalid_argument);
  EXPECT_THROW(make_asymmetric_wedge(20, 40, -1), std::invalid_argument);
}

TEST(Bodies, UnionsAndTransformsCompose) {
  // A union of a sphere and a rotated box, the whole shape pitched and moved: the device SDF
  // against the same construction done on the host with Eigen.
  const Eigen::Quaterniond qbox(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const Eigen::Vector3d tbox(-0.1, 0.05, 0.2), csphere(0.3, 0, 0), tshape(0.4, -0.2, 1.1);
  const double r = 0.15, theta = 8 * pi / 180;
  const Eigen::Vector3d half(0.2, 0.1, 0.05);
  BodyShape shape;
  shape.add(placed(make_sphere(r), RigidTransform::translation_by(csphere.x(), csphere.y(), csphere.z())));
  shape.add(placed(make_box(half.x(), half.y(), half.z()),
                   RigidTransform::from_quaternion(qbox.w(), qbox.x(), qbox.y(), qbox.z(), tbox.x(), tbox.y(), tbox.z())));
  shape.placement = RigidTransform::pitched(8, tshape.x(), tshape.y(), tshape.z());
  // Nose-up pitch: a rotation by -theta about +y.
  const Eigen::Matrix3d rshape = Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  auto host_sdf = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d b = rshape.transpose() * (p - tshape);
    const double ds = (b - csphere).norm() - r;
    const Eigen::Vector3d q = qbox.conjugate() * (b - tbox);
    const Eigen::Vector3d d = q.cwiseAbs() - half;
    const double db = d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    return std::min(ds, db);
  };
  const int npts = 3000;
  PointView pts("test::points", npts);
  View1 phi("test::phi", npts);
  auto hp = Kokkos::create_mirror_view(pts);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int m = 0; m < npts; ++m)
    for (int e = 0; e < 3; ++e) hp(m, e) = tshape[e] + u(gen);
  Kokkos::deep_copy(pts, hp);
  evaluate_sdf(shape, pts, phi);
  auto hphi = Kokkos::create_mirror_view_and_copy(HostSpace(), phi);
  double worst = 0;
  long inside = 0;
  for (int m = 0; m < npts; ++m) {
    const double ref = host_sdf(Eigen::Vector3d(hp(m, 0), hp(m, 1), hp(m, 2)));
    worst = std::max(worst, std::abs(hphi(m) - ref));
    inside += ref < 0;
  }
  EXPECT_LT(worst, 1e-13);  // the same arithmetic in another order
  EXPECT_GT(inside, 10);    // the points do probe both primitives' insides
  EXPECT_THROW(
      {
        BodyShape full;
        for (int m = 0; m <= BodyShape::max_primitives; ++m) full.add(make_sphere(1));
      },
      std::length_error);
}

TEST(Bodies, PlaneCutIsExact) {
  // A tilted plane z = 0.5 + 0.2 x - 0.15 y through a 3D grid (the top face of a huge rotated
  // box): phi is linear, so the reconstruction is exact and the body volume below the plane is
  // the prism's, 0.432 m^3, to round-off, for any subdivision.
  const Grid grid(zoned(0, 1, 0.3, 0.7, 0.07), uniform_axis(0, 0.8, 9), zoned(0, 1.2, 0.4, 0.8, 0.05));
  const double a = 0.2, b = -0.15, z0 = 0.5;
  const Eigen::Vector3d n = Eigen::Vector3d(-a, -b, 1).normalized();
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n);
  const Eigen::Vector3d centre = Eigen::Vector3d(0, 0, z0) - 50 * n;
  const BodyShape plane = shape_of(
      placed(make_box(50, 50, 50), RigidTransform::from_quaternion(q.w(), q.x(), q.y(), q.z(), centre.x(), centre.y(),
                                                                   centre.z())));
  const double exact = 0.8 * z0 + a * 0.5 * 0.8 + b * 0.5 * 0.64;
  for (int s : {1, 3}) {
    const Cut c = run_cut(grid, plane, s);
    EXPECT_NEAR(c.geo.body_volume, exact, 1e-11) << "s = " << s;
    // The open surface's area vector is the plane's: 0.8 m^2 of (x, y) shadow times (-a, -b, 1).
    EXPECT_NEAR(c.geo.total_area_vector[0], -a * 0.8, 1e-11);
    EXPECT_NEAR(c.geo.total_area_vector[1], -b * 0.8, 1e-11);
    EXPECT_NEAR(c.geo.total_area_vector[2], 0.8, 1e-11);
    EXPECT_NEAR(c.geo.surface_area, 0.8 * std::sqrt(1 + a * a + b * b), 1e-11);
    EXPECT_LT(check_consistency(grid, c).worst_mismatch, 1e-12);
  }
}

TEST(Bodies, CutCellAccuracyTable) {
  // The measured accuracy quoted in docs/bodies.md. Wedge (beta = 30 deg, c = 0.3 m) at h = 0.01
  // for s = 1, 2, 4, 8; a circle (r = 0.2 m, smooth: second order) for h = 0.02, 0.01, 0.005.
  const double beta = 30 * pi / 180, c = 0.3;
  const Grid grid = section_grid(0.01);
  const BodyShape wedge = shape_of(make_wedge(30, c), RigidTransform::translation_by(0.00317, 0, 0.00213));
  const double exact = c * c * std::tan(beta);
  double previous = 0;
  for (int s : {1, 2, 4, 8}) {
    const Cut w = run_cut(grid, wedge, s);
    // The reconstruction's error: without the fluid that cells divided by the chines' tips gave
    // up (an O(h^2) part of a cell each, whatever s: Bodies.ThinPartsDoNotJoinTheFluidOnBothSides).
    const double err = std::abs((w.geo.body_volume - w.geo.dropped_volume) / span(grid) - exact) / exact;
    std::printf("wedge h = 0.01, s = %d: relative area error %.2e (%ld divided cells gave up %.2e of it)\n", s, err,
                w.geo.divided_cells, w.geo.dropped_volume / span(grid) / exact);
    if (s > 1) {
      EXPECT_LT(err, previous) << "s = " << s;  // finer sampling, smaller vertex error
    }
    // The divided cells at the chines keep S equal to the aperture differences.
    EXPECT_LT(check_consistency(grid, w).worst_mismatch, 1e-12) << "s = " << s;
    previous = err;
  }
  const BodyShape circle = shape_of(make_cylinder_y(0.2), RigidTransform::translation_by(0.0123, 0, 0.0971));
  double errors[3];
  for (int level = 0; level < 3; ++level) {
    const double h = 0.02 / (1 << level);
    const Grid g = section_grid(h);
    const Cut w = run_cut(g, circle, 1);
    errors[level] = std::abs(w.geo.body_volume / span(g) - pi * 0.04) / (pi * 0.04);
    std::printf("circle r = 0.2, h = %.4f, s = 1: relative area error %.2e\n", h, errors[level]);
  }
  // Linear interpolation of a smooth boundary: O(h^2), a ratio near 4 per halving; [3, 5.5]
  // leaves room for the cells' changing positions relative to the circle.
  for (int level = 0; level < 2; ++level) {
    EXPECT_GT(errors[level] / errors[level + 1], 3.0);
    EXPECT_LT(errors[level] / errors[level + 1], 5.5);
  }
}

TEST(Bodies, ThinPartsDoNotJoinTheFluidOnBothSides) {
  // A plate 0.4 of a cell thick inside one row of cells (h = 0.1 m, s = 4): z in [0.52, 0.56] m
  // of the cells [0.5, 0.6], x in [0.31, 0.69]. The cells 4 and 5 hold fluid below it (0.2 of the
  // cell) and above it (0.4) and nothing around it: as one control volume each would join the two
  // sides through the plate, as the 21 mm cells at the Yettou wedge's chine did (docs/bodies.md,
  // section 3). Each keeps its larger part, the upper one, exactly: phi is linear in the sub-cells
  // the plate's faces cross. The end cells 3 and 6 are whole: their fluid goes around the ends.
  const Grid grid(uniform_axis(0, 1, 10), uniform_axis(0, 0.1, 1), uniform_axis(0, 1, 10));
  const double h = 0.1, volume = h * h * 0.1;
  const BodyShape plate = shape_of(placed(make_box(0.19, 0.2, 0.02), RigidTransform::translation_by(0.5, 0.05, 0.54)));
  const Cut c = run_cut(grid, plate, 4);
  EXPECT_EQ(c.geo.divided_cells, 2);
  EXPECT_NEAR(c.geo.dropped_volume, 2 * 0.2 * volume, 1e-15);
  auto f = Kokkos::create_mirror_view_and_copy(HostSpace(), c.fraction);
  auto ax = Kokkos::create_mirror_view_and_copy(HostSpace(), c.aperture.x);
  auto az = Kokkos::create_mirror_view_and_copy(HostSpace(), c.aperture.z);
  auto index = Kokkos::create_mirror_view_and_copy(HostSpace(), c.geo.surface_index);
  auto sv = Kokkos::create_mirror_view_and_copy(HostSpace(), c.geo.surface.area_vector);
  const int g = grid.metric().ng, j = g, k = g + 5;
  for (int i = g + 4; i <= g + 5; ++i) {
    EXPECT_NEAR(f(i, j, k), 0.4, 1e-12) << "cell " << i - g;
    EXPECT_EQ(az(i, j, k), 0.0) << "the face below the plate's cell " << i - g << " leads into the dropped part";
    EXPECT_EQ(az(i, j, k + 1), 1.0) << "cell " << i - g;
    // The cell below sees the closed face as a wall, its normal into that cell's fluid (-z).
    ASSERT_GE(index(i, j, k - 1), 0) << "cell " << i - g;
    EXPECT_NEAR(sv(index(i, j, k - 1), 2), -h * 0.1, 1e-15);
  }
  // The x-faces of the divided cells keep the upper part only, the end cells' sides included.
  for (int i = g + 4; i <= g + 6; ++i) EXPECT_NEAR(ax(i, j, k), 0.4, 1e-12) << "face " << i - g;
  EXPECT_GT(f(g + 3, j, k), 0.6) << "an end cell, whole";
  const Consistency k_all = check_consistency(grid, c);
  EXPECT_LT(k_all.worst_mismatch, 1e-12);
  EXPECT_EQ(k_all.bad_faces, 0);
  EXPECT_EQ(k_all.bad_fraction, 0);
  for (int e = 0; e < 3; ++e) EXPECT_LT(std::abs(c.geo.total_area_vector[e]), 1e-13 * k_all.total_abs);
  // With s = 1 (cell corners only) the plate is not seen at all: nothing is divided.
  EXPECT_EQ(run_cut(grid, plate, 1).geo.divided_cells, 0);
}

TEST(Bodies, SmallCellsHaveAFlooredVolumeAndAMergeTarget) {
  const Grid grid = section_grid(0.01);
  const BodyShape wedge = shape_of(make_wedge(30, 0.3), RigidTransform::translation_by(0.00317, 0, 0.00213));
  const Cut w = run_cut(grid, wedge, 2);
  auto f = Kokkos::create_mirror_view_and_copy(HostSpace(), w.fraction);
  auto vf = Kokkos::create_mirror_view_and_copy(HostSpace(), w.geo.vof_fraction);
  auto cells = Kokkos::create_mirror_view_and_copy(HostSpace(), w.geo.surface.cell);
  auto target = Kokkos::create_mirror_view_and_copy(HostSpace(), w.geo.surface.merge_target);
  auto sv = Kokkos::create_mirror_view_and_copy(HostSpace(), w.geo.surface.area_vector);
  auto cx = Kokkos::create_mirror_view_and_copy(HostSpace(), grid.metric().centre[0]);
  auto cz = Kokkos::create_mirror_view_and_copy(HostSpace(), grid.metric().centre[2]);
  const double thr = w.geo.small_cell_threshold;
  long small = 0;
  for (int m = 0; m < w.geo.surface.size; ++m) {
    const int i = cells(m, 0), j = cells(m, 1), k = cells(m, 2);
    const double fr = f(i, j, k);
    EXPECT_DOUBLE_EQ(vf(i, j, k), fr > 0 ? std::max(fr, thr) : 0.0);
    const int ti = target(m, 0), tj = target(m, 1), tk = target(m, 2);
    if (fr > 0 && fr < thr) {
      ++small;
      // The partner is a neighbour, not small itself, and lies on the fluid side of the surface.
      EXPECT_LE(std::abs(ti - i) + std::abs(tj - j) + std::abs(tk - k), 3);
      EXPECT_GE(f(ti, tj, tk), thr);
      EXPECT_GT(sv(m, 0) * (cx(ti) - cx(i)) + sv(m, 2) * (cz(tk) - cz(k)), 0);
    } else {
      EXPECT_EQ(ti, i);
      EXPECT_EQ(tj, j);
      EXPECT_EQ(tk, k);
    }
  }
  EXPECT_EQ(small, w.geo.small_cells);
  EXPECT_GT(small, 0);  // a sharp wedge on a Cartesian grid always makes some
}

namespace {

using Tri = std::array<std::array<float, 3>, 3>;

// The cube [lo, hi]^3, counter-clockwise seen from outside, 12 triangles.
std::vector<Tri> cube_triangles(float lo, float hi) {
  auto v = [&](int m) { return std::array<float, 3>{(m & 1) ? hi : lo, (m & 2) ? hi : lo, (m & 4) ? hi : lo}; };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Tri> t;
  for (const auto& q : quads) {
    t.push_back({v(q[0]), v(q[1]), v(q[2])});
    t.push_back({v(q[0]), v(q[2]), v(q[3])});
  }
  return t;
}

void write_ascii(const fs::path& p, const std::vector<Tri>& tris) {
  std::ofstream out(p);
  out.precision(9);
  out << "solid cube\n";
  for (const auto& t : tris) {
    out << "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& v : t) out << "      vertex " << v[0] << " " << v[1] << " " << v[2] << "\n";
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid cube\n";
}

void write_binary(const fs::path& p, const std::vector<Tri>& tris) {
  std::ofstream out(p, std::ios::binary);
  char header[80] = {};
  std::strncpy(header, "solid binary cube written by test_bodies (a binary STL may start with solid)", 79);
  out.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
  out.write(reinterpret_cast<const char*>(&n), 4);  // little-endian hosts (x86, ARM)
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (const auto& v : t) out.write(reinterpret_cast<const char*>(v.data()), 12);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

}  // namespace

TEST(Bodies, StlReadAndClosedCheck) {
  const fs::path dir = fs::temp_directory_path() / ("plunge_test_stl_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Coordinates exact in float, so the binary file holds the same numbers as the ASCII one.
  const float lo = 0.25f, hi = 0.625f;
  const double side = hi - lo;
  const std::vector<Tri> tris = cube_triangles(lo, hi);
  write_ascii(dir / "cube_ascii.stl", tris);
  write_binary(dir / "cube_binary.stl", tris);
  const TriangleMesh ascii = read_stl((dir / "cube_ascii.stl").string());
  const TriangleMesh binary = read_stl((dir / "cube_binary.stl").string());
  EXPECT_EQ(ascii.vertices.size(), 8u);  // welded
  EXPECT_EQ(ascii.triangles.size(), 12u);
  EXPECT_EQ(ascii.vertices, binary.vertices);
  EXPECT_EQ(ascii.triangles, binary.triangles);
  EXPECT_NEAR(enclosed_volume(ascii), side * side * side, 1e-15);

  // One triangle removed: three edges lose a partner.
  std::vector<Tri> open = tris;
  open.pop_back();
  const fs::path open_path = dir / "cube_open.stl";
  write_ascii(open_path, open);
  try {
    read_stl(open_path.string());
    FAIL() << "an open surface was accepted";
  } catch (const StlError& e) {
    EXPECT_NE(std::string(e.what()).find(open_path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  // A syntax error names the line.
  const fs::path bad = dir / "bad.stl";
  std::ofstream(bad) << "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 1 2\n";
  try {
    read_stl(bad.string());
    FAIL() << "a malformed file was accepted";
  } catch (const StlError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ":4:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_stl((dir / "missing.stl").string()), StlError);

  // Cut cells of the STL cube on a 3D grid not aligned with it, against the analytic box: both
  // are exact distances near the surface, so the fractions agree to round-off.
  const Grid grid(uniform_axis(0, 1, 23), uniform_axis(0, 0.9, 21), uniform_axis(0, 1.1, 19));
  const int s = 2;
  CellField f_stl = grid.make_cell_field("test::f_stl"), f_box = grid.make_cell_field("test::f_box");
  FaceField a_stl = grid.make_face_field("test::a_stl"), a_box = grid.make_face_field("test::a_box");
  CutCellOptions opt;
  opt.subdivisions = s;
  const CutCellGeometry g_stl = compute_cut_cells(grid.metric(), ascii, f_stl, a_stl, opt);
  const double mid = 0.5 * (lo + hi);
  const BodyShape box = shape_of(placed(make_box(side / 2, side / 2, side / 2), RigidTransform::translation_by(mid, mid, mid)));
  const CutCellGeometry g_box = compute_cut_cells(grid.metric(), box, f_box, a_box, opt);
  auto hs = Kokkos::create_mirror_view_and_copy(HostSpace(), f_stl);
  auto hb = Kokkos::create_mirror_view_and_copy(HostSpace(), f_box);
  double worst = 0;
  for (size_t m = 0; m < hs.size(); ++m) worst = std::max(worst, std::abs(hs.data()[m] - hb.data()[m]));
  EXPECT_LT(worst, 1e-12);
  // Volume: exact on the faces; each of the 12 edges (right angles) is rounded within the
  // vertex bound per unit length, on sub-cells of the largest spacing / s.
  const double hsub = (1.1 / 19) / s;
  const double bound = 12 * side * vertex_area_bound(pi / 2, hsub);
  std::printf("STL cube volume %.8f exact %.8f: error %.2e (relative %.2e), bound %.2e\n", g_stl.body_volume,
              side * side * side, g_stl.body_volume - side * side * side,
              (g_stl.body_volume - side * side * side) / (side * side * side), bound);
  EXPECT_LT(std::abs(g_stl.body_volume - side * side * side), bound);
  EXPECT_NEAR(g_stl.body_volume, g_box.body_volume, 1e-13);
  Cut c{g_stl, f_stl, a_stl};
  const Consistency k = check_consistency(grid, c);
  EXPECT_LT(k.worst_mismatch, 1e-12);
  for (int e = 0; e < 3; ++e) EXPECT_LT(std::abs(g_stl.total_area_vector[e]), 1e-13 * k.total_abs);
  fs::remove_all(dir);
}

TEST(Bodies, CutCellCentroidsOfAPlaneAreExact) {
  // A plane body (a huge box) tilted 20 degrees about y, the fluid above it: its signed distance
  // is affine, so the piecewise-linear cut is exact and so must be the fluid centroids of the
  // cells and the open parts' centroids of the faces (CutCellOptions::centroids), against the
  // rectangles and segments clipped by the line (tests/unit/half_plane.hpp).
  const Grid grid(uniform_axis(0, 0.2, 20), uniform_axis(0, 0.01, 1), uniform_axis(0, 0.2, 20));
  const double tilt = 20 * M_PI / 180, z0 = 0.0831;
  const Eigen::Vector3d n(-std::sin(tilt), 0, std::cos(tilt));
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n);
  const Eigen::Vector3d centre = Eigen::Vector3d(0.1, 0, z0) - 50 * n;
  const BodyShape plane = shape_of(
      placed(make_box(50, 50, 50), RigidTransform::from_quaternion(q.w(), q.x(), q.y(), q.z(), centre.x(), centre.y(),
                                                                   centre.z())));
  const plunge::testing::Eta eta = [&](double x, double z) { return n.x() * (x - 0.1) + n.z() * (z - z0); };
  CellField fraction = grid.make_cell_field("test::fluid_fraction");
  FaceField aperture = grid.make_face_field("test::aperture");
  CutCellOptions opt;
  opt.centroids = true;
  const CutCellGeometry geo = compute_cut_cells(grid.metric(), plane, fraction, aperture, opt);
  ASSERT_TRUE(geo.centroids.given());
  const GridMetric& g = grid.metric();
  auto xf = Kokkos::create_mirror_view_and_copy(HostSpace(), g.face[0]);
  auto zf = Kokkos::create_mirror_view_and_copy(HostSpace(), g.face[2]);
  auto xc = Kokkos::create_mirror_view_and_copy(HostSpace(), g.centre[0]);
  auto zc = Kokkos::create_mirror_view_and_copy(HostSpace(), g.centre[2]);
  auto ff = Kokkos::create_mirror_view_and_copy(HostSpace(), fraction);
  auto cx = Kokkos::create_mirror_view_and_copy(HostSpace(), geo.centroids.cell[0]);
  auto cz = Kokkos::create_mirror_view_and_copy(HostSpace(), geo.centroids.cell[2]);
  auto fx = Kokkos::create_mirror_view_and_copy(HostSpace(), geo.centroids.face[0][2]);  // x faces: their z
  auto fz = Kokkos::create_mirror_view_and_copy(HostSpace(), geo.centroids.face[2][0]);  // z faces: their x
  const int ng = g.ng, j = ng;
  double worst_cell = 0, worst_face = 0;
  int cut = 0;
  for (int i = ng; i < ng + 20; ++i)
    for (int k = ng; k < ng + 20; ++k) {
      double ex, ez;
      plunge::testing::half_plane_centroid(eta, xf(i), xf(i + 1), zf(k), zf(k + 1), xc(i), zc(k), ex, ez);
      if (ff(i, j, k) > 0 && ff(i, j, k) < 1) ++cut;
      worst_cell = std::fmax(worst_cell, std::fmax(std::fabs(cx(i, j, k) - ex), std::fabs(cz(i, j, k) - ez)));
      double middle;
      if (plunge::testing::half_plane_segment(eta, xf(i), zf(k), xf(i), zf(k + 1), middle) > 0)
        worst_face = std::fmax(worst_face, std::fabs(fx(i, j, k) - (zf(k) + middle * (zf(k + 1) - zf(k)))));
      if (plunge::testing::half_plane_segment(eta, xf(i), zf(k), xf(i + 1), zf(k), middle) > 0)
        worst_face = std::fmax(worst_face, std::fabs(fz(i, j, k) - (xf(i) + middle * (xf(i + 1) - xf(i)))));
    }
  std::cout << "[ bodies ] plane at 20 deg: " << cut << " cut cells, largest centroid error " << worst_cell
            << " m (cells), " << worst_face << " m (faces), on 1 cm cells\n";
  EXPECT_GT(cut, 20);
  EXPECT_LT(worst_cell, 1e-12);  // round-off on 1 cm cells
  EXPECT_LT(worst_face, 1e-12);
}
