// Body geometry as signed distance functions (docs/architecture.md section 3): phi < 0 inside the body,
// phi > 0 in the fluid, |phi| the distance to the surface (exact for every primitive here; a
// union or an intersection gives a lower bound of the distance, which is all the cut-cell code
// needs: a cell whose corners all have |phi| larger than its diagonal holds no surface).
//
// Everything a kernel evaluates is a plain struct with inline point functions: no virtual calls,
// no std:: containers, so a BodyShape is captured by value in a Kokkos kernel and compiles for
// CUDA. A shape is a union of up to BodyShape::max_primitives primitives, each with its own rigid
// placement in the body frame, and the whole shape has one placement in the grid frame.
//
// Frames (docs/architecture.md section 3): x forward, y spanwise, z up. The wedges are prisms extruded along
// y with their cross-section in the (x, z) plane and the keel at the body origin. The pitch angle
// theta is positive nose-up; nose-up is a NEGATIVE rotation about +y in this right-handed frame
// (a rotation by +phi about y turns +x towards -z), so the rotation angle about y is -theta.
#pragma once

#include "kernels/types.hpp"

#include <string>
#include <utility>
#include <vector>

namespace plunge::bodies {

// x_parent = rotation x_local + translation.
struct RigidTransform {
  Real rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Real translation[3] = {0, 0, 0};

  KOKKOS_INLINE_FUNCTION void to_local(const Real p[3], Real out[3]) const {
    const Real d[3] = {p[0] - translation[0], p[1] - translation[1], p[2] - translation[2]};
    for (int a = 0; a < 3; ++a) out[a] = rotation[0][a] * d[0] + rotation[1][a] * d[1] + rotation[2][a] * d[2];
  }
  KOKKOS_INLINE_FUNCTION void to_parent(const Real q[3], Real out[3]) const {
    for (int a = 0; a < 3; ++a)
      out[a] = rotation[a][0] * q[0] + rotation[a][1] * q[1] + rotation[a][2] * q[2] + translation[a];
  }

  // Host constructors.
  static RigidTransform translation_by(double x, double y, double z);
  // Unit quaternion (w, x, y, z; normalised here) local -> parent, then the translation.
  static RigidTransform from_quaternion(double w, double x, double y, double z, double tx = 0, double ty = 0,
                                        double tz = 0);
  // Rotation by `angle` [rad] about +y, then the translation.
  static RigidTransform rotation_about_y(double angle, double tx = 0, double ty = 0, double tz = 0);
  // The body pitched nose-up by pitch_deg (rotation by -pitch about +y), its origin moved to (tx, ty, tz).
  static RigidTransform pitched(double pitch_deg, double tx = 0, double ty = 0, double tz = 0);
  // outer o this: x -> outer(this(x)).
  RigidTransform then(const RigidTransform& outer) const;
};

enum class PrimitiveKind : int { convex_prism = 0, box = 1, sphere = 2, cylinder_y = 3, elliptic_cylinder_y = 4 };

constexpr int max_polygon_vertices = 8;

// One convex primitive in its own frame, placed in the body frame by `placement`.
//  convex_prism: convex polygon in (x, z), counter-clockwise, extruded along y over |y| <= half_span
//                (half_span = 0: unbounded, the 2D bodies);
//  box:          |x| <= half_extent[0], ...;  sphere: |p| <= radius;
//  cylinder_y:   x^2 + z^2 <= radius^2, |y| <= half_span (0: unbounded);
//  elliptic_cylinder_y: (x / half_extent[0])^2 + (z / half_extent[2])^2 <= 1, |y| <= half_span.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::box;
  RigidTransform placement;
  int vertex_count = 0;
  Real vertex_x[max_polygon_vertices] = {};
  Real vertex_z[max_polygon_vertices] = {};
  Real half_span = 0;
  Real half_extent[3] = {0, 0, 0};
  Real radius = 0;
};

// Signed distance to a convex polygon in (x, z) (counter-clockwise): the distance to the nearest
// edge, negative inside. Exact on both sides.
KOKKOS_INLINE_FUNCTION Real polygon_sdf(const Primitive& p, Real x, Real z) {
  bool inside = true;
  Real d2 = 1e300;
  const int n = p.vertex_count;
  for (int e = 0; e < n; ++e) {
    const int f = e + 1 == n ? 0 : e + 1;
    const Real ax = p.vertex_x[e], az = p.vertex_z[e];
    const Real ex = p.vertex_x[f] - ax, ez = p.vertex_z[f] - az;
    const Real wx = x - ax, wz = z - az;
    // Counter-clockwise: the interior is to the left of every edge, where ex wz - ez wx > 0.
    if (ex * wz - ez * wx < 0) inside = false;
    Real t = (wx * ex + wz * ez) / (ex * ex + ez * ez);
    t = kmath::fmin(kmath::fmax(t, Real(0)), Real(1));
    const Real dx = wx - t * ex, dz = wz - t * ez;
    d2 = kmath::fmin(d2, dx * dx + dz * dz);
  }
  const Real d = kmath::sqrt(d2);
  return inside ? -d : d;
}

// Signed distance to the ellipse (x / a)^2 + (z / b)^2 = 1, to first order in the distance:
// k0 (k0 - 1) / k1 with k0 = |(x / a, z / b)|, k1 = |(x / a^2, z / b^2)|, which is f / |grad f| of
// f = k0^2 - 1 scaled by k0 (exact on the ellipse, the right sign everywhere, and the distance to
// first order near it: what the cut cells use). Exact for a circle.
KOKKOS_INLINE_FUNCTION Real ellipse_sdf(Real a, Real b, Real x, Real z) {
  const Real k0 = kmath::sqrt((x / a) * (x / a) + (z / b) * (z / b));
  const Real k1 = kmath::sqrt((x / (a * a)) * (x / (a * a)) + (z / (b * b)) * (z / (b * b)));
  if (!(k1 > 0)) return -kmath::fmin(a, b);  // the centre
  return k0 * (k0 - 1) / k1;
}

// Exact distance of the extrusion of a 2D shape with section distance d2 over |y| <= half_span.
KOKKOS_INLINE_FUNCTION Real extrude_y(Real d2, Real y, Real half_span) {
  if (!(half_span > 0)) return d2;
  const Real dy = kmath::abs(y) - half_span;
  const Real ox = kmath::fmax(d2, Real(0)), oy = kmath::fmax(dy, Real(0));
  return kmath::fmin(kmath::fmax(d2, dy), Real(0)) + kmath::sqrt(ox * ox + oy * oy);
}

// Signed distance of a primitive at a body-frame point.
KOKKOS_INLINE_FUNCTION Real primitive_sdf(const Primitive& p, const Real body_point[3]) {
  Real q[3];
  p.placement.to_local(body_point, q);
  switch (p.kind) {
    case PrimitiveKind::convex_prism:
      return extrude_y(polygon_sdf(p, q[0], q[2]), q[1], p.half_span);
    case PrimitiveKind::box: {
      Real outside2 = 0, inside = -1e300;
      for (int a = 0; a < 3; ++a) {
        const Real d = kmath::abs(q[a]) - p.half_extent[a];
        const Real o = kmath::fmax(d, Real(0));
        outside2 += o * o;
        inside = kmath::fmax(inside, d);
      }
      return kmath::sqrt(outside2) + kmath::fmin(inside, Real(0));
    }
    case PrimitiveKind::sphere:
      return kmath::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) - p.radius;
    case PrimitiveKind::cylinder_y:
      return extrude_y(kmath::sqrt(q[0] * q[0] + q[2] * q[2]) - p.radius, q[1], p.half_span);
    case PrimitiveKind::elliptic_cylinder_y:
      return extrude_y(ellipse_sdf(p.half_extent[0], p.half_extent[2], q[0], q[2]), q[1], p.half_span);
  }
  return Real(1e300);
}

// A union of primitives, placed in the grid frame. The body does not move in grid coordinates
// (the whole grid moves with it, docs/architecture.md section 3), so `placement` is fixed for a run.
struct BodyShape {
  static constexpr int max_primitives = 8;
  int primitive_count = 0;
  Primitive primitive[max_primitives];
  RigidTransform placement;  // body frame -> grid frame

  // phi at a grid-frame point: the minimum over the primitives (the union).
  KOKKOS_INLINE_FUNCTION Real sdf(Real x, Real y, Real z) const {
    const Real g[3] = {x, y, z};
    Real b[3];
    placement.to_local(g, b);
    Real phi = Real(1e300);
    for (int m = 0; m < primitive_count; ++m) phi = kmath::fmin(phi, primitive_sdf(primitive[m], b));
    return phi;
  }

  // Host: appends a primitive; throws std::length_error when the shape is full.
  BodyShape& add(const Primitive& p);
};

// ---- Host builders (bodies/geometry.cpp); each throws std::invalid_argument naming the bad value.

// Convex polygon in (x, z), either orientation (stored counter-clockwise), at most
// max_polygon_vertices vertices; half_span 0: unbounded along y.
Primitive make_convex_prism(const std::vector<std::pair<double, double>>& xz, double half_span = 0);

// Symmetric wedge: keel at the origin, deadrise beta, half-width c, chines at (+-c, c tan beta),
// a flat deck at z = c tan beta + deck_above_chine (with vertical sides above the chines when
// deck_above_chine > 0). Cross-section area c^2 tan beta + 2 c deck_above_chine.
Primitive make_wedge(double deadrise_deg, double half_width, double deck_above_chine = 0, double half_span = 0);

// Asymmetric wedge of section 3.2.1 of the paper: keel at the origin, left flank (towards -x)
// with deadrise beta_L, right flank (towards +x) with beta_R, both chines at the same height h
// above the keel, deck flat at the chine height (plus deck_above_chine). The paper keeps the
// vertex angle and the height constant while beta_L and beta_R change: the vertex angle is
// 180 deg - beta_L - beta_R, so a family of constant vertex angle has beta_L + beta_R constant
// (the symmetric member has beta = (beta_L + beta_R) / 2). It is the symmetric wedge rotated about
// its keel by (beta_L - beta_R) / 2 and cut by the horizontal deck at height h.
Primitive make_asymmetric_wedge(double beta_left_deg, double beta_right_deg, double height,
                                double deck_above_chine = 0, double half_span = 0);

struct AsymmetricWedgeDimensions {
  double left_width = 0;         // m: chine at (-left_width, h), left_width = h / tan beta_L
  double right_width = 0;        // m: chine at (+right_width, h), right_width = h / tan beta_R
  double vertex_angle_deg = 0;   // 180 - beta_L - beta_R
  double section_area = 0;       // m^2: h (left_width + right_width) / 2
  double average_deadrise_deg = 0;  // eq (15): tan(beta_bar) = 2 tan bL tan bR / (tan bL + tan bR)
};
AsymmetricWedgeDimensions asymmetric_wedge_dimensions(double beta_left_deg, double beta_right_deg, double height);

Primitive make_box(double half_x, double half_y, double half_z);
Primitive make_sphere(double radius);
Primitive make_cylinder_y(double radius, double half_span = 0);
// Semi-axis a along x, b along z; half_span 0: unbounded along y.
Primitive make_elliptic_cylinder_y(double semi_axis_x, double semi_axis_z, double half_span = 0);

// The primitive moved by `t` (applied after its current placement).
Primitive placed(Primitive p, const RigidTransform& t);

// ---- Device evaluation (for parity tests and diagnostics): phi at each point (grid frame).
using PointView = Kokkos::View<Real* [3], Kokkos::LayoutRight, MemSpace>;
inline void evaluate_sdf(const BodyShape& shape, const PointView& points, const View1& phi) {
  const BodyShape s = shape;
  Kokkos::parallel_for(
      "bodies::evaluate_sdf", Kokkos::RangePolicy<ExecSpace>(0, points.extent(0)), KOKKOS_LAMBDA(int m) {
        phi(m) = s.sdf(points(m, 0), points(m, 1), points(m, 2));
      });
}

}  // namespace plunge::bodies
