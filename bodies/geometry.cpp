// Host builders of the body primitives (see geometry.hpp for the conventions).
#include "bodies/geometry.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace plunge::bodies {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

void require_angle(const char* where, const char* name, double value_deg) {
  require(std::isfinite(value_deg) && value_deg > 0 && value_deg < 90,
          std::string(where) + ": " + name + " = " + num(value_deg) + " deg is outside (0, 90)");
}

void require_positive(const char* where, const char* name, double value) {
  require(std::isfinite(value) && value > 0, std::string(where) + ": " + name + " = " + num(value) + " must be > 0");
}

void require_non_negative(const char* where, const char* name, double value) {
  require(std::isfinite(value) && value >= 0, std::string(where) + ": " + name + " = " + num(value) + " must be >= 0");
}

}  // namespace

RigidTransform RigidTransform::translation_by(double x, double y, double z) {
  RigidTransform t;
  t.translation[0] = x;
  t.translation[1] = y;
  t.translation[2] = z;
  return t;
}

RigidTransform RigidTransform::from_quaternion(double w, double x, double y, double z, double tx, double ty,
                                               double tz) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  require(std::isfinite(n) && n > 0, "RigidTransform::from_quaternion: the quaternion has zero length");
  w /= n;
  x /= n;
  y /= n;
  z /= n;
  RigidTransform t = translation_by(tx, ty, tz);
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t.rotation[a][b] = r[a][b];
  return t;
}

RigidTransform RigidTransform::rotation_about_y(double angle, double tx, double ty, double tz) {
  RigidTransform t = translation_by(tx, ty, tz);
  const double c = std::cos(angle), s = std::sin(angle);
  t.rotation[0][0] = c;
  t.rotation[0][2] = s;
  t.rotation[2][0] = -s;
  t.rotation[2][2] = c;
  return t;
}

RigidTransform RigidTransform::pitched(double pitch_deg, double tx, double ty, double tz) {
  // Nose-up is a negative rotation about +y (geometry.hpp).
  return rotation_about_y(-pitch_deg * deg, tx, ty, tz);
}

RigidTransform RigidTransform::then(const RigidTransform& outer) const {
  RigidTransform t;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double s = 0;
      for (int c = 0; c < 3; ++c) s += outer.rotation[a][c] * rotation[c][b];
      t.rotation[a][b] = s;
    }
    double s = outer.translation[a];
    for (int c = 0; c < 3; ++c) s += outer.rotation[a][c] * translation[c];
    t.translation[a] = s;
  }
  return t;
}

BodyShape& BodyShape::add(const Primitive& p) {
  if (primitive_count >= max_primitives)
    throw std::length_error("BodyShape::add: a shape holds at most " + std::to_string(max_primitives) +
                            " primitives");
  primitive[primitive_count++] = p;
  return *this;
}

Primitive make_convex_prism(const std::vector<std::pair<double, double>>& xz, double half_span) {
  const int n = static_cast<int>(xz.size());
  require(n >= 3 && n <= max_polygon_vertices, "make_convex_prism: " + std::to_string(n) +
                                                   " vertices; a polygon needs 3 to " +
                                                   std::to_string(max_polygon_vertices));
  require_non_negative("make_convex_prism", "half_span", half_span);
  double area2 = 0;
  for (int e = 0; e < n; ++e) {
    const auto& a = xz[e];
    const auto& b = xz[(e + 1) % n];
    require(std::isfinite(a.first) && std::isfinite(a.second), "make_convex_prism: vertex " + std::to_string(e) +
                                                                    " is not finite");
    area2 += a.first * b.second - b.first * a.second;
  }
  require(area2 != 0, "make_convex_prism: the polygon has zero area");
  const double orient = area2 > 0 ? 1 : -1;
  Primitive p;
  p.kind = PrimitiveKind::convex_prism;
  p.vertex_count = n;
  p.half_span = half_span;
  for (int e = 0; e < n; ++e) {
    const int src = orient > 0 ? e : n - 1 - e;
    p.vertex_x[e] = xz[src].first;
    p.vertex_z[e] = xz[src].second;
  }
  // Convex: every turn is to the left (collinear vertices allowed).
  const double scale = std::abs(area2);
  for (int e = 0; e < n; ++e) {
    const int f = (e + 1) % n, g = (e + 2) % n;
    const double cross = (p.vertex_x[f] - p.vertex_x[e]) * (p.vertex_z[g] - p.vertex_z[f]) -
                         (p.vertex_z[f] - p.vertex_z[e]) * (p.vertex_x[g] - p.vertex_x[f]);
    require(cross >= -1e-12 * scale, "make_convex_prism: the polygon is not convex at vertex " + std::to_string(f));
  }
  return p;
}

Primitive make_wedge(double deadrise_deg, double half_width, double deck_above_chine, double half_span) {
  require_angle("make_wedge", "deadrise_deg", deadrise_deg);
  require_positive("make_wedge", "half_width", half_width);
  require_non_negative("make_wedge", "deck_above_chine", deck_above_chine);
  const double c = half_width, chine = c * std::tan(deadrise_deg * deg);
  if (deck_above_chine > 0) {
    const double top = chine + deck_above_chine;
    return make_convex_prism({{0, 0}, {c, chine}, {c, top}, {-c, top}, {-c, chine}}, half_span);
  }
  return make_convex_prism({{0, 0}, {c, chine}, {-c, chine}}, half_span);
}

AsymmetricWedgeDimensions asymmetric_wedge_dimensions(double beta_left_deg, double beta_right_deg, double height) {
  require_angle("asymmetric_wedge", "beta_left_deg", beta_left_deg);
  require_angle("asymmetric_wedge", "beta_right_deg", beta_right_deg);
  require_positive("asymmetric_wedge", "height", height);
  const double tl = std::tan(beta_left_deg * deg), tr = std::tan(beta_right_deg * deg);
  AsymmetricWedgeDimensions d;
  d.left_width = height / tl;
  d.right_width = height / tr;
  d.vertex_angle_deg = 180 - beta_left_deg - beta_right_deg;
  d.section_area = 0.5 * height * (d.left_width + d.right_width);
  d.average_deadrise_deg = std::atan(2 * tl * tr / (tl + tr)) / deg;
  return d;
}

Primitive make_asymmetric_wedge(double beta_left_deg, double beta_right_deg, double height,
                                double deck_above_chine, double half_span) {
  const AsymmetricWedgeDimensions d = asymmetric_wedge_dimensions(beta_left_deg, beta_right_deg, height);
  require_non_negative("make_asymmetric_wedge", "deck_above_chine", deck_above_chine);
  if (deck_above_chine > 0) {
    const double top = height + deck_above_chine;
    return make_convex_prism(
        {{0, 0}, {d.right_width, height}, {d.right_width, top}, {-d.left_width, top}, {-d.left_width, height}},
        half_span);
  }
  return make_convex_prism({{0, 0}, {d.right_width, height}, {-d.left_width, height}}, half_span);
}

Primitive make_box(double half_x, double half_y, double half_z) {
  require_positive("make_box", "half_x", half_x);
  require_positive("make_box", "half_y", half_y);
  require_positive("make_box", "half_z", half_z);
  Primitive p;
  p.kind = PrimitiveKind::box;
  p.half_extent[0] = half_x;
  p.half_extent[1] = half_y;
  p.half_extent[2] = half_z;
  return p;
}

Primitive make_sphere(double radius) {
  require_positive("make_sphere", "radius", radius);
  Primitive p;
  p.kind = PrimitiveKind::sphere;
  p.radius = radius;
  return p;
}

Primitive make_cylinder_y(double radius, double half_span) {
  require_positive("make_cylinder_y", "radius", radius);
  require_non_negative("make_cylinder_y", "half_span", half_span);
  Primitive p;
  p.kind = PrimitiveKind::cylinder_y;
  p.radius = radius;
  p.half_span = half_span;
  return p;
}

Primitive make_elliptic_cylinder_y(double semi_axis_x, double semi_axis_z, double half_span) {
  require_positive("make_elliptic_cylinder_y", "semi_axis_x", semi_axis_x);
  require_positive("make_elliptic_cylinder_y", "semi_axis_z", semi_axis_z);
  require_non_negative("make_elliptic_cylinder_y", "half_span", half_span);
  Primitive p;
  p.kind = PrimitiveKind::elliptic_cylinder_y;
  p.half_extent[0] = semi_axis_x;
  p.half_extent[2] = semi_axis_z;
  p.half_span = half_span;
  return p;
}

Primitive placed(Primitive p, const RigidTransform& t) {
  p.placement = p.placement.then(t);
  return p;
}

}  // namespace plunge::bodies
