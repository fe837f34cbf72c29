// The lattice signed distance of a mesh, and moving a mesh (stl_surface.hpp); reading an STL
// file is bodies/stl_reader.cpp.
#include "bodies/stl_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

namespace plunge::bodies {

using Vec = std::array<double, 3>;

TriangleMesh transformed(const TriangleMesh& mesh, const RigidTransform& t) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) {
    const Real p[3] = {v[0], v[1], v[2]};
    Real q[3];
    t.to_parent(p, q);
    v = {q[0], q[1], q[2]};
  }
  return out;
}

namespace {

// Side of the column point p (shifted by (e, e^2), e -> 0+) relative to the directed edge a -> b
// in the (x, y) projection: +1 left, -1 right. The edge is evaluated in a canonical order of its
// endpoints, so the two triangles sharing it get exactly opposite answers.
int edge_side(const double a[2], const double b[2], const double p[2]) {
  const bool swap = b[0] < a[0] || (b[0] == a[0] && b[1] < a[1]);
  const double* lo = swap ? b : a;
  const double* hi = swap ? a : b;
  const double ex = hi[0] - lo[0], ey = hi[1] - lo[1];
  const double d = ex * (p[1] - lo[1]) - ey * (p[0] - lo[0]);
  int s;
  if (d != 0)
    s = d > 0 ? 1 : -1;
  else if (ey != 0)
    s = -ey > 0 ? 1 : -1;  // the e term of d(p + (e, e^2)) = d + ex e^2 - ey e
  else if (ex != 0)
    s = ex > 0 ? 1 : -1;  // the e^2 term
  else
    return 0;  // a == b in projection
  return swap ? -s : s;
}

// First index with coord >= x, and last index with coord <= x (coords ascending).
int first_at_or_above(const std::vector<double>& c, double x) {
  return static_cast<int>(std::lower_bound(c.begin(), c.end(), x) - c.begin());
}
int last_at_or_below(const std::vector<double>& c, double x) {
  return static_cast<int>(std::upper_bound(c.begin(), c.end(), x) - c.begin()) - 1;
}

}  // namespace

LatticeSampler mesh_lattice_sdf(const TriangleMesh& mesh, const GridMetric& metric, int s) {
  if (s < 1 || s > 16) throw std::invalid_argument("mesh_lattice_sdf: subdivisions = " + std::to_string(s) +
                                                   " is outside [1, 16]");
  const int ng = metric.ng;
  std::vector<double> coord[3];
  int len[3];
  for (int d = 0; d < 3; ++d) {
    auto face = Kokkos::create_mirror_view_and_copy(HostSpace(), metric.face[d]);
    auto width = Kokkos::create_mirror_view_and_copy(HostSpace(), metric.width[d]);
    const int np = metric.n[d] + 2 * ng;
    len[d] = s * np + 1;
    coord[d].resize(len[d]);
    for (int ii = 0; ii < len[d]; ++ii) {
      const int c = ii / s, m = ii - c * s;
      coord[d][ii] = m == 0 ? face(c) : face(c) + width(c) * (double(m) / double(s));
    }
  }
  const double far = std::numeric_limits<double>::max() / 4;
  const std::size_t n01 = static_cast<std::size_t>(len[1]) * len[2];
  std::vector<double> dist(static_cast<std::size_t>(len[0]) * n01, far);
  auto at = [&](int i, int j, int k) { return static_cast<std::size_t>(i) * n01 + static_cast<std::size_t>(j) * len[2] + k; };

  // Magnitude near the surface: every lattice point within s steps of a triangle's box.
  for (const auto& t : mesh.triangles) {
    const Vec& a = mesh.vertices[t[0]];
    const Vec& b = mesh.vertices[t[1]];
    const Vec& c = mesh.vertices[t[2]];
    int lo[3], hi[3];
    bool outside = false;
    for (int d = 0; d < 3; ++d) {
      const double mn = std::min({a[d], b[d], c[d]}), mx = std::max({a[d], b[d], c[d]});
      lo[d] = std::max(0, last_at_or_below(coord[d], mn) - s);
      hi[d] = std::min(len[d] - 1, first_at_or_above(coord[d], mx) + s);
      if (lo[d] > hi[d]) outside = true;
    }
    if (outside) continue;
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k) {
          double& dd = dist[at(i, j, k)];
          dd = std::min(dd, point_triangle_distance({coord[0][i], coord[1][j], coord[2][k]}, a, b, c));
        }
  }

  // Orientation: when every edge is walked once each way by its two triangles, the triangles
  // agree on a side, and the sign of the enclosed volume says whether that side is outside. Then
  // each crossing of a column enters or leaves the body, and a column that enters twice before
  // leaving passes through two solids that overlap (or one inside the other): ray parity would
  // count their overlap as outside. Without a consistent orientation only parity is used.
  int outward = 0;  // +1: counter-clockwise seen from outside, -1: clockwise, 0: not consistent
  {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : mesh.triangles)
      for (int m = 0; m < 3; ++m) ++directed[{t[m], t[(m + 1) % 3]}];
    bool consistent = true;
    for (const auto& [edge, count] : directed)
      if (count != 1 || directed.count({edge.second, edge.first}) == 0) consistent = false;
    const double volume = enclosed_volume(mesh);
    if (consistent && volume != 0) outward = volume > 0 ? 1 : -1;
  }

  // Sign: crossings of each lattice column with the surface, each with +1 where the column
  // enters the body going up (for a consistent orientation) and -1 where it leaves.
  struct Crossing {
    double z;
    int enters;
    bool operator<(const Crossing& o) const { return z < o.z; }
  };
  std::vector<std::vector<Crossing>> crossings(static_cast<std::size_t>(len[0]) * len[1]);
  for (const auto& t : mesh.triangles) {
    const Vec& a = mesh.vertices[t[0]];
    const Vec& b = mesh.vertices[t[1]];
    const Vec& c = mesh.vertices[t[2]];
    const double pa[2] = {a[0], a[1]}, pb[2] = {b[0], b[1]}, pc[2] = {c[0], c[1]};
    const double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area2 == 0) continue;  // vertical: a shifted column never meets it
    const int i0 = std::max(0, first_at_or_above(coord[0], std::min({a[0], b[0], c[0]})));
    const int i1 = std::min(len[0] - 1, last_at_or_below(coord[0], std::max({a[0], b[0], c[0]})));
    const int j0 = std::max(0, first_at_or_above(coord[1], std::min({a[1], b[1], c[1]})));
    const int j1 = std::min(len[1] - 1, last_at_or_below(coord[1], std::max({a[1], b[1], c[1]})));
    const double zmin = std::min({a[2], b[2], c[2]}), zmax = std::max({a[2], b[2], c[2]});
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const double p[2] = {coord[0][i], coord[1][j]};
        const int s0 = edge_side(pa, pb, p), s1 = edge_side(pb, pc, p), s2 = edge_side(pc, pa, p);
        if (s0 == 0 || s0 != s1 || s1 != s2) continue;
        // Height of the triangle's plane over p (barycentric weights of the projection).
        const double wb = ((p[0] - a[0]) * (c[1] - a[1]) - (p[1] - a[1]) * (c[0] - a[0])) / area2;
        const double wc = ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / area2;
        const double z = a[2] + wb * (b[2] - a[2]) + wc * (c[2] - a[2]);
        // Outward normal up (its projection counter-clockwise for outward = +1): the column leaves.
        const int enters = area2 > 0 ? -outward : outward;
        crossings[static_cast<std::size_t>(i) * len[1] + j].push_back({std::min(zmax, std::max(zmin, z)), enters});
      }
  }

  View3 phi("bodies::mesh_phi", len[0], len[1], len[2]);
  auto h = Kokkos::create_mirror_view(phi);
  for (int i = 0; i < len[0]; ++i)
    for (int j = 0; j < len[1]; ++j) {
      auto& col = crossings[static_cast<std::size_t>(i) * len[1] + j];
      if (col.size() % 2 != 0)
        throw StlError(mesh.source + ": the column x = " + std::to_string(coord[0][i]) + ", y = " +
                       std::to_string(coord[1][j]) + " crosses the surface " + std::to_string(col.size()) +
                       " times (odd): the surface is not watertight");
      std::sort(col.begin(), col.end());
      if (outward != 0) {
        int inside = 0;
        for (std::size_t m = 0; m < col.size(); ++m) {
          inside += col[m].enters;
          if (inside > 1 && m + 1 < col.size() && col[m + 1].z > col[m].z)
            throw StlError(mesh.source + ": the surface holds solids that overlap (or one inside another): the column x = " +
                           std::to_string(coord[0][i]) + ", y = " + std::to_string(coord[1][j]) +
                           " enters the body twice without leaving it between z = " + std::to_string(col[m].z) +
                           " and " + std::to_string(col[m + 1].z) + "; merge them into one closed surface");
        }
      }
      std::size_t below = 0;
      for (int k = 0; k < len[2]; ++k) {
        while (below < col.size() && col[below].z < coord[2][k]) ++below;
        const double d = dist[at(i, j, k)];
        h(i, j, k) = (below % 2 == 1) ? -d : d;
      }
    }
  Kokkos::deep_copy(phi, h);
  LatticeSampler sampler;
  sampler.phi = phi;
  sampler.lattice.g = metric;
  sampler.lattice.s = s;
  return sampler;
}

}  // namespace plunge::bodies
