// Cut-cell (embedded boundary) geometry of a body on the Cartesian grid, computed once at start
// (docs/architecture.md section 3: the body does not move in grid coordinates).
//
// What it gives, in grid coordinates and on the padded grid (ghosts included):
//   fluid_fraction  each cell's fluid volume fraction (1: no body in the cell, 0: solid);
//   aperture        each face's open-area fraction;
//   the embedded surface, one entry per interior cell that holds part of the body's surface: the
//   area vector S = integral of n dA (n the body's outward normal, into the fluid), the area, the
//   centroid, for the pressure and shear force integration F = -sum p S + ...;
//   the body volume, and what the flow solver needs for small cells (docs/bodies.md).
//
// Method: a piecewise-linear reconstruction of phi (the signed distance, geometry.hpp). Each cell
// is split into s^3 sub-cells (s = CutCellOptions::subdivisions), each sub-cell into the six Kuhn
// tetrahedra around its main diagonal, and phi is interpolated linearly in each tetrahedron from
// its values at the vertices. The volume fraction of a tetrahedron and the area fraction of a
// triangle under a linear function have closed forms, so the fractions are exact wherever phi is
// linear over the sub-cell: exact for a plane, with errors only in the sub-cells around edges and
// corners of the body. Kuhn tetrahedra split every face along the same diagonal (from its low
// corner to its high corner) from both sides, so the faces' apertures are exactly the traces of
// the cells' reconstructed bodies: the embedded surface of each cell closes its fluid polyhedron,
// and S computed from the cut polygons equals the aperture differences
//     S = sum_d (aperture_d(hi) A_d(hi) - aperture_d(lo) A_d(lo)) e_d   (divergence theorem)
// to round-off. phi <= 0 counts as solid, so a body face lying on a grid face closes that face
// and its wall belongs to the fluid cell.
#pragma once

#include "bodies/geometry.hpp"
#include "kernels/grid_metric.hpp"
#include "kernels/scalar_transport.hpp"

#include <string>

namespace plunge::bodies {

struct TriangleMesh;  // bodies/stl_surface.hpp

// The sampling lattice: the grid's faces with each cell split into s equal parts per axis.
// Lattice index ii along axis d lies in cell ii / s, at the fraction (ii % s) / s of its width.
struct Lattice {
  GridMetric g;
  int s = 1;
  KOKKOS_INLINE_FUNCTION Real coord(int d, int ii) const {
    const int c = ii / s, m = ii - c * s;
    return m == 0 ? g.face[d](c) : g.face[d](c) + g.width[d](c) * (Real(m) / Real(s));
  }
};

// phi at lattice points: evaluated from an analytic shape ...
struct ShapeSampler {
  BodyShape shape;
  Lattice lattice;
  KOKKOS_INLINE_FUNCTION Real operator()(int ii, int jj, int kk) const {
    return shape.sdf(lattice.coord(0, ii), lattice.coord(1, jj), lattice.coord(2, kk));
  }
};

// ... or read from values stored on the lattice (STL surfaces, computed on the host).
struct LatticeSampler {
  View3 phi;  // extent s * (n + 2g) + 1 per axis
  Lattice lattice;
  KOKKOS_INLINE_FUNCTION Real operator()(int ii, int jj, int kk) const { return phi(ii, jj, kk); }
};

namespace cut {

KOKKOS_INLINE_FUNCTION bool fluid(Real phi) { return phi > 0; }

// Fraction of the edge from a fluid vertex (phi_f > 0) towards a solid one (phi_s <= 0) that is
// fluid: the zero of the linear interpolant. The denominator is < 0, never 0.
KOKKOS_INLINE_FUNCTION Real crossing(Real phi_f, Real phi_s) { return phi_f / (phi_f - phi_s); }

// Fluid area fraction of a triangle under the linear interpolant of its vertex values.
KOKKOS_INLINE_FUNCTION Real triangle_fluid_fraction(Real p0, Real p1, Real p2) {
  const Real p[3] = {p0, p1, p2};
  const int nf = int(fluid(p0)) + int(fluid(p1)) + int(fluid(p2));
  if (nf == 0) return 0;
  if (nf == 3) return 1;
  if (nf == 1) {  // a fluid corner triangle at vertex c, similar to the whole with ratios t_a, t_b
    const int c = fluid(p0) ? 0 : (fluid(p1) ? 1 : 2);
    const int a = c == 2 ? 0 : c + 1, b = a == 2 ? 0 : a + 1;
    return crossing(p[c], p[a]) * crossing(p[c], p[b]);
  }
  const int a = !fluid(p0) ? 0 : (!fluid(p1) ? 1 : 2);  // the one solid vertex
  const int b = a == 2 ? 0 : a + 1, c = b == 2 ? 0 : b + 1;
  return 1 - (1 - crossing(p[b], p[a])) * (1 - crossing(p[c], p[a]));
}

KOKKOS_INLINE_FUNCTION Real det3(const Real u[3], const Real v[3], const Real w[3]) {
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

// |volume of tet (a, b, c, d)| * 6.
KOKKOS_INLINE_FUNCTION Real tet_volume6(const Real a[3], const Real b[3], const Real c[3], const Real d[3]) {
  const Real u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Real v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Real w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return kmath::abs(det3(u, v, w));
}

KOKKOS_INLINE_FUNCTION void lerp3(const Real a[3], const Real b[3], Real t, Real out[3]) {
  for (int m = 0; m < 3; ++m) out[m] = a[m] + t * (b[m] - a[m]);
}

// Fluid volume fraction of a tetrahedron under the linear interpolant of its vertex values.
// The fraction is affine-invariant, so the two-and-two case is computed in the reference
// tetrahedron (volume 1/6): the fluid part is the convex hull of the two fluid vertices c, d and
// the four edge crossings, split into three tetrahedra fanned from c.
KOKKOS_INLINE_FUNCTION Real tet_fluid_fraction(const Real p[4]) {
  const int nf = int(fluid(p[0])) + int(fluid(p[1])) + int(fluid(p[2])) + int(fluid(p[3]));
  if (nf == 0) return 0;
  if (nf == 4) return 1;
  if (nf == 1) {
    int d = 0;
    while (!fluid(p[d])) ++d;
    Real f = 1;
    for (int m = 0; m < 4; ++m)
      if (m != d) f *= crossing(p[d], p[m]);
    return f;
  }
  if (nf == 3) {
    int a = 0;
    while (fluid(p[a])) ++a;
    Real f = 1;
    for (int m = 0; m < 4; ++m)
      if (m != a) f *= 1 - crossing(p[m], p[a]);
    return 1 - f;
  }
  int fl[2], so[2], nfl = 0, nso = 0;
  for (int m = 0; m < 4; ++m) {
    if (fluid(p[m]))
      fl[nfl++] = m;
    else
      so[nso++] = m;
  }
  const Real ref[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int c = fl[0], d = fl[1], a = so[0], b = so[1];
  Real pca[3], pcb[3], pda[3], pdb[3];
  lerp3(ref[c], ref[a], crossing(p[c], p[a]), pca);
  lerp3(ref[c], ref[b], crossing(p[c], p[b]), pcb);
  lerp3(ref[d], ref[a], crossing(p[d], p[a]), pda);
  lerp3(ref[d], ref[b], crossing(p[d], p[b]), pdb);
  return tet_volume6(ref[c], ref[d], pda, pdb) + tet_volume6(ref[c], pca, pcb, pdb) +
         tet_volume6(ref[c], pca, pdb, pda);
}

// Adds the cut polygon of a tetrahedron (physical vertices x, values p) to the running sums: the
// area vector oriented into the fluid (the body's outward normal), its magnitude, and the
// magnitude-weighted centroid. Returns whether the tetrahedron is cut.
KOKKOS_INLINE_FUNCTION bool add_tet_cut(const Real x[4][3], const Real p[4], Real area_vector[3], Real& area,
                                        Real moment[3]) {
  const int nf = int(fluid(p[0])) + int(fluid(p[1])) + int(fluid(p[2])) + int(fluid(p[3]));
  if (nf == 0 || nf == 4) return false;
  Real q[4][3];
  int nq = 0, any_fluid = 0;
  if (nf == 1 || nf == 3) {
    const bool lone_fluid = nf == 1;
    int v = 0;
    while (fluid(p[v]) != lone_fluid) ++v;
    for (int m = 0; m < 4; ++m) {
      if (m == v) continue;
      if (lone_fluid)
        lerp3(x[v], x[m], crossing(p[v], p[m]), q[nq++]);
      else
        lerp3(x[m], x[v], crossing(p[m], p[v]), q[nq++]);
    }
    any_fluid = lone_fluid ? v : (v == 0 ? 1 : 0);
  } else {
    int fl[2], so[2], nfl = 0, nso = 0;
    for (int m = 0; m < 4; ++m) {
      if (fluid(p[m]))
        fl[nfl++] = m;
      else
        so[nso++] = m;
    }
    const int c = fl[0], d = fl[1], a = so[0], b = so[1];
    // A cycle: consecutive crossings share a face of the tetrahedron.
    lerp3(x[c], x[a], crossing(p[c], p[a]), q[0]);
    lerp3(x[c], x[b], crossing(p[c], p[b]), q[1]);
    lerp3(x[d], x[b], crossing(p[d], p[b]), q[2]);
    lerp3(x[d], x[a], crossing(p[d], p[a]), q[3]);
    nq = 4;
    any_fluid = c;
  }
  // Area vector of the planar polygon: half the cross product of its diagonals (or two edges).
  Real e1[3], e2[3];
  for (int m = 0; m < 3; ++m) {
    e1[m] = q[2][m] - q[0][m];
    e2[m] = (nq == 4 ? q[3][m] - q[1][m] : q[1][m] - q[0][m]);
  }
  // (q2 - q0) x (q1 - q0) for a triangle would be minus the usual order; the orientation is
  // fixed below from a fluid vertex, so only the magnitude and the line matter here.
  Real s[3] = {Real(0.5) * (e1[1] * e2[2] - e1[2] * e2[1]), Real(0.5) * (e1[2] * e2[0] - e1[0] * e2[2]),
               Real(0.5) * (e1[0] * e2[1] - e1[1] * e2[0])};
  const Real towards_fluid = s[0] * (x[any_fluid][0] - q[0][0]) + s[1] * (x[any_fluid][1] - q[0][1]) +
                             s[2] * (x[any_fluid][2] - q[0][2]);
  if (towards_fluid < 0)
    for (int m = 0; m < 3; ++m) s[m] = -s[m];
  const Real mag = kmath::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (int m = 0; m < 3; ++m) area_vector[m] += s[m];
  area += mag;
  // Centroid: a triangle's vertex mean; a quadrilateral as two triangles weighted by area.
  if (nq == 3) {
    for (int m = 0; m < 3; ++m) moment[m] += mag * (q[0][m] + q[1][m] + q[2][m]) / 3;
  } else {
    Real u[3], v[3], w[3];
    for (int m = 0; m < 3; ++m) {
      u[m] = q[1][m] - q[0][m];
      v[m] = q[2][m] - q[0][m];
      w[m] = q[3][m] - q[0][m];
    }
    const Real c1[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const Real c2[3] = {v[1] * w[2] - v[2] * w[1], v[2] * w[0] - v[0] * w[2], v[0] * w[1] - v[1] * w[0]};
    const Real a1 = Real(0.5) * kmath::sqrt(c1[0] * c1[0] + c1[1] * c1[1] + c1[2] * c1[2]);
    const Real a2 = Real(0.5) * kmath::sqrt(c2[0] * c2[0] + c2[1] * c2[1] + c2[2] * c2[2]);
    const Real sum = a1 + a2;
    for (int m = 0; m < 3; ++m) {
      const Real t1 = (q[0][m] + q[1][m] + q[2][m]) / 3, t2 = (q[0][m] + q[2][m] + q[3][m]) / 3;
      moment[m] += sum > 0 ? mag * (a1 * t1 + a2 * t2) / sum : mag * (q[0][m] + q[1][m] + q[2][m] + q[3][m]) / 4;
    }
  }
  return true;
}

// Vertex corners (bit 0: +x, bit 1: +y, bit 2: +z) of Kuhn tetrahedron t in 0..5: the monotone
// path 0 -> e_a -> e_a + e_b -> (1, 1, 1) for the permutation (a, b, c) number t.
KOKKOS_INLINE_FUNCTION void kuhn_tet(int t, int v[4]) {
  const int first = t / 2;
  int second = first == 2 ? 0 : first + 1;
  if (t % 2) second = second == 2 ? 0 : second + 1;
  v[0] = 0;
  v[1] = 1 << first;
  v[2] = v[1] | (1 << second);
  v[3] = 7;
}

// Adds the volume of the tetrahedron (a, b, c, d) and its first moment (volume times centroid).
KOKKOS_INLINE_FUNCTION void add_tet_moment(const Real a[3], const Real b[3], const Real c[3], const Real d[3],
                                           Real& volume, Real moment[3]) {
  Real u[3], v[3], w[3];
  for (int m = 0; m < 3; ++m) u[m] = b[m] - a[m], v[m] = c[m] - a[m], w[m] = d[m] - a[m];
  const Real det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
  const Real vol = kmath::abs(det) / 6;
  volume += vol;
  for (int m = 0; m < 3; ++m) moment[m] += vol * (a[m] + b[m] + c[m] + d[m]) / 4;
}

// The point where phi = 0 on the edge from x_u (phi_u) to x_v (phi_v), of opposite signs.
KOKKOS_INLINE_FUNCTION void edge_zero(const Real xu[3], Real pu, const Real xv[3], Real pv, Real out[3]) {
  const Real t = pu / (pu - pv);
  for (int m = 0; m < 3; ++m) out[m] = xu[m] + t * (xv[m] - xu[m]);
}

// Volume and first moment of the part of the tetrahedron x[4] on the side `side` (true: fluid,
// phi > 0) of the linear interpolant of p[4], added to volume and moment. One vertex on that
// side: the corner tetrahedron; three: the whole less the other side's corner; two: the prism
// between the two edges' crossings (its quadrilateral faces lie in the tetrahedron's faces and
// the cut plane, so they are plane), split into three tetrahedra.
KOKKOS_INLINE_FUNCTION void add_tet_side_moment(const Real x[4][3], const Real p[4], bool side, Real& volume,
                                                Real moment[3]) {
  int in[4], out[4], ni = 0, no = 0;
  for (int m = 0; m < 4; ++m) {
    if (fluid(p[m]) == side)
      in[ni++] = m;
    else
      out[no++] = m;
  }
  if (ni == 0) return;
  if (ni == 4) {
    add_tet_moment(x[0], x[1], x[2], x[3], volume, moment);
    return;
  }
  if (ni == 1) {
    Real q[3][3];
    for (int m = 0; m < 3; ++m) edge_zero(x[in[0]], p[in[0]], x[out[m]], p[out[m]], q[m]);
    add_tet_moment(x[in[0]], q[0], q[1], q[2], volume, moment);
    return;
  }
  if (ni == 3) {
    Real whole_v = 0, whole_m[3] = {0, 0, 0}, corner_v = 0, corner_m[3] = {0, 0, 0};
    add_tet_moment(x[0], x[1], x[2], x[3], whole_v, whole_m);
    add_tet_side_moment(x, p, !side, corner_v, corner_m);
    volume += whole_v - corner_v;
    for (int m = 0; m < 3; ++m) moment[m] += whole_m[m] - corner_m[m];
    return;
  }
  // Two and two: the prism (A, a_c, a_d) - (B, b_c, b_d), A and B on this side, c and d not.
  const int A = in[0], B = in[1], C = out[0], D = out[1];
  Real ac[3], ad[3], bc[3], bd[3];
  edge_zero(x[A], p[A], x[C], p[C], ac);
  edge_zero(x[A], p[A], x[D], p[D], ad);
  edge_zero(x[B], p[B], x[C], p[C], bc);
  edge_zero(x[B], p[B], x[D], p[D], bd);
  add_tet_moment(x[A], ac, ad, x[B], volume, moment);
  add_tet_moment(ac, ad, x[B], bc, volume, moment);
  add_tet_moment(ad, x[B], bc, bd, volume, moment);
}

// Area and first moment (in its two coordinates) of the fluid part of the triangle x[3] under the
// linear interpolant of p[3], added to area and moment.
KOKKOS_INLINE_FUNCTION void add_triangle_moment(const Real a[2], const Real b[2], const Real c[2], Real sign, Real& area,
                                                Real moment[2]) {
  const Real ar = Real(0.5) * kmath::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  area += sign * ar;
  for (int m = 0; m < 2; ++m) moment[m] += sign * ar * (a[m] + b[m] + c[m]) / 3;
}

KOKKOS_INLINE_FUNCTION void add_triangle_fluid_moment(const Real x[3][2], const Real p[3], Real& area, Real moment[2]) {
  const int nf = int(fluid(p[0])) + int(fluid(p[1])) + int(fluid(p[2]));
  if (nf == 0) return;
  if (nf == 3) {
    add_triangle_moment(x[0], x[1], x[2], 1, area, moment);
    return;
  }
  // The lone vertex (fluid when nf = 1, solid when nf = 2) and its corner triangle.
  int lone = 0;
  while ((fluid(p[lone]) ? 1 : 0) != (nf == 1 ? 1 : 0)) ++lone;
  const int o1 = (lone + 1) % 3, o2 = (lone + 2) % 3;
  Real q1[2], q2[2];
  const Real t1 = p[lone] / (p[lone] - p[o1]), t2 = p[lone] / (p[lone] - p[o2]);
  for (int m = 0; m < 2; ++m) {
    q1[m] = x[lone][m] + t1 * (x[o1][m] - x[lone][m]);
    q2[m] = x[lone][m] + t2 * (x[o2][m] - x[lone][m]);
  }
  if (nf == 1) {
    add_triangle_moment(x[lone], q1, q2, 1, area, moment);
  } else {
    add_triangle_moment(x[0], x[1], x[2], 1, area, moment);
    add_triangle_moment(x[lone], q1, q2, -1, area, moment);
  }
}

// Whether every corner of a box (cell or face) has |phi| larger than the box's diagonal and one
// sign: then no surface crosses the box (phi is a distance lower bound, geometry.hpp) and its
// fraction is 0 or 1 without sub-sampling. Sets `fluid_side` to the side.
KOKKOS_INLINE_FUNCTION bool uniform(const Real* corners, int n, Real diag, bool& fluid_side) {
  bool all_fluid = true, all_solid = true;
  for (int c = 0; c < n; ++c) {
    all_fluid = all_fluid && corners[c] > diag;
    all_solid = all_solid && corners[c] < -diag;
  }
  fluid_side = all_fluid;
  return all_fluid || all_solid;
}

// The tangential axes of a face normal to d, in cyclic order.
KOKKOS_INLINE_FUNCTION void face_axes(int d, int& a1, int& a2) {
  a1 = d == 2 ? 0 : d + 1;
  a2 = a1 == 2 ? 0 : a1 + 1;
}

}  // namespace cut

// Calls visit(a, b, c, v, p) for each Kuhn tetrahedron of cell (i, j, k): (a, b, c) its sub-cell
// (offsets along x, y, z), v its four corners (bit 0: +x, bit 1: +y, bit 2: +z, kuhn_tet), p the
// values of phi there. The order (x outermost) fixes the order of the callers' sums.
template <class Sampler, class Visit>
KOKKOS_INLINE_FUNCTION void for_each_kuhn_tet(const Sampler& f, int i, int j, int k, Visit&& visit) {
  const int s = f.lattice.s;
  const int base[3] = {s * i, s * j, s * k};
  for (int a = 0; a < s; ++a)
    for (int b = 0; b < s; ++b)
      for (int c = 0; c < s; ++c) {
        Real phi[8];
        for (int m = 0; m < 8; ++m) phi[m] = f(base[0] + a + (m & 1), base[1] + b + ((m >> 1) & 1), base[2] + c + (m >> 2));
        for (int t = 0; t < 6; ++t) {
          int v[4];
          cut::kuhn_tet(t, v);
          const Real p[4] = {phi[v[0]], phi[v[1]], phi[v[2]], phi[v[3]]};
          visit(a, b, c, v, p);
        }
      }
}

// Fluid volume fraction of cell (i, j, k) (padded indices); has_surface: the reconstructed
// surface crosses the cell (some tetrahedron has vertices on both sides). `corners`: phi at the
// cell's 8 corners (bit 0: +x, bit 1: +y, bit 2: +z), for the test that skips uncut cells.
template <class Sampler>
KOKKOS_INLINE_FUNCTION Real cell_fluid_fraction(const Sampler& f, const Real corners[8], int i, int j, int k,
                                                bool& has_surface) {
  const Lattice& L = f.lattice;
  const int s = L.s;
  const Real w0 = L.g.width[0](i), w1 = L.g.width[1](j), w2 = L.g.width[2](k);
  has_surface = false;
  bool fluid_side = false;
  if (cut::uniform(corners, 8, kmath::sqrt(w0 * w0 + w1 * w1 + w2 * w2), fluid_side)) return fluid_side ? 1 : 0;
  Real sum = 0;
  for_each_kuhn_tet(f, i, j, k, [&](int, int, int, const int*, const Real* p) {
    sum += cut::tet_fluid_fraction(p);
    const int nf = int(cut::fluid(p[0])) + int(cut::fluid(p[1])) + int(cut::fluid(p[2])) + int(cut::fluid(p[3]));
    if (nf > 0 && nf < 4) has_surface = true;
  });
  // All Kuhn tetrahedra of a sub-cell, and all sub-cells of a cell, have equal volumes.
  return sum / (6 * s * s * s);
}

// The same with the corners sampled here.
template <class Sampler>
KOKKOS_INLINE_FUNCTION Real cell_fluid_fraction(const Sampler& f, int i, int j, int k, bool& has_surface) {
  const int s = f.lattice.s;
  Real corners[8];
  for (int c = 0; c < 8; ++c) corners[c] = f(s * (i + (c & 1)), s * (j + ((c >> 1) & 1)), s * (k + (c >> 2)));
  return cell_fluid_fraction(f, corners, i, j, k, has_surface);
}

// The open-area fraction of face (i, j, k) normal to axis d (padded face indices: face i is the
// low face of cell i). The face is split into s^2 sub-faces, each into two triangles along the
// low-to-high diagonal, the trace of the cells' Kuhn tetrahedra. `corners`: phi at the face's
// corners, (0,0), (1,0), (0,1), (1,1) along its tangential axes (face_axes).
template <class Sampler>
KOKKOS_INLINE_FUNCTION Real face_aperture(const Sampler& f, const Real corners[4], int d, int i, int j, int k) {
  const Lattice& L = f.lattice;
  const int s = L.s;
  int a1, a2;
  cut::face_axes(d, a1, a2);
  const int idx[3] = {i, j, k};
  const Real w1 = L.g.width[a1](idx[a1]), w2 = L.g.width[a2](idx[a2]);
  int lat[3] = {s * i, s * j, s * k};
  const int b1 = lat[a1], b2 = lat[a2];
  bool fluid_side = false;
  if (cut::uniform(corners, 4, kmath::sqrt(w1 * w1 + w2 * w2), fluid_side)) return fluid_side ? 1 : 0;
  Real sum = 0;
  for (int u = 0; u < s; ++u)
    for (int v = 0; v < s; ++v) {
      Real phi[4];  // (0,0), (1,0), (0,1), (1,1) in (a1, a2)
      for (int c = 0; c < 4; ++c) {
        lat[a1] = b1 + u + (c & 1);
        lat[a2] = b2 + v + (c >> 1);
        phi[c] = f(lat[0], lat[1], lat[2]);
      }
      sum += Real(0.5) * (cut::triangle_fluid_fraction(phi[0], phi[1], phi[3]) +
                          cut::triangle_fluid_fraction(phi[0], phi[2], phi[3]));
    }
  return sum / (s * s);
}

// The same with the corners sampled here.
template <class Sampler>
KOKKOS_INLINE_FUNCTION Real face_aperture(const Sampler& f, int d, int i, int j, int k) {
  const int s = f.lattice.s;
  int a1, a2;
  cut::face_axes(d, a1, a2);
  int lat[3] = {s * i, s * j, s * k};
  const int b1 = lat[a1], b2 = lat[a2];
  Real corners[4];
  for (int c = 0; c < 4; ++c) {
    lat[a1] = b1 + s * (c & 1);
    lat[a2] = b2 + s * (c >> 1);
    corners[c] = f(lat[0], lat[1], lat[2]);
  }
  return face_aperture(f, corners, d, i, j, k);
}

// ---- Cells that the body divides into separate fluid parts.
// A body thinner than a cell (a wedge's chine, a plate, a fin) can leave fluid on both of its
// sides inside one cell. As one control volume, that cell joins the two sides: the flow passes
// through the body, through the cell's small openings, and a 2 mm x 21 mm cell at the 25-degree
// chine of the Yettou drop carried air through the wedge at 100 m/s until the run stopped
// (docs/bodies.md, section 3). Such a cell keeps only its largest part, by fluid volume: the
// others count as solid, and so do the openings that lead into them, from both sides. The parts
// are the connected components of the fluid vertices of the cell's sampling lattice, joined along
// the edges of the Kuhn tetrahedra (the seven directions with components in {0, 1}): the fluid part
// of a tetrahedron under a linear interpolant is convex and holds its fluid vertices, so two
// tetrahedra share fluid exactly when they share a fluid vertex. A body thinner than a sub-cell is
// not seen here any more than in the fractions (the tip of a chine within h/s of its edge).

constexpr int kMaxSubdivisions = 8;                 // the local arrays below are sized for it
constexpr int kMaxCellVertices = (kMaxSubdivisions + 1) * (kMaxSubdivisions + 1) * (kMaxSubdivisions + 1);
constexpr int kMaxFluidParts = 8;                   // a cell with more is left whole

// The fluid vertices of one cell's lattice ((s + 1)^3 of them, index a + n (b + n c), n = s + 1),
// as a union-find forest: parent -1 for a solid vertex.
struct FluidParts {
  short parent[kMaxCellVertices];
  int n = 0;      // lattice vertices per axis, s + 1
  int parts = 0;  // connected fluid parts (0: no fluid vertex)
  int kept = -1;  // the root of the part the cell keeps
  Real kept_fraction = 0;  // its fluid volume over the cell's (a divided cell's fluid fraction)
  KOKKOS_INLINE_FUNCTION int root(int v) const {
    while (parent[v] != v) v = parent[v];
    return v;
  }
  KOKKOS_INLINE_FUNCTION int vertex(int a, int b, int c) const { return a + n * (b + n * c); }
  // Whether the fluid at local lattice vertex (a, b, c) belongs to the kept part.
  KOKKOS_INLINE_FUNCTION bool kept_vertex(int a, int b, int c) const {
    const int v = vertex(a, b, c);
    return parent[v] >= 0 && root(v) == kept;
  }
};

namespace cut {

// The index (0..3) of a fluid vertex of a tetrahedron or triangle, -1 if none.
KOKKOS_INLINE_FUNCTION int a_fluid_vertex(const Real* p, int n) {
  for (int m = 0; m < n; ++m)
    if (fluid(p[m])) return m;
  return -1;
}

}  // namespace cut

// The embedded surface inside cell (i, j, k): area vector (into the fluid), area, centroid.
struct CellSurface {
  Real area_vector[3] = {0, 0, 0};
  Real area = 0;
  Real centroid[3] = {0, 0, 0};
};

// Adds the cut polygons of cell (i, j, k) to `out` and `moment` (area-weighted centroids): of the
// whole cell, or of its kept part only when `keep` is given (a divided cell).
template <class Sampler>
KOKKOS_INLINE_FUNCTION void add_cell_polygons(const Sampler& f, int i, int j, int k, const FluidParts* keep,
                                              CellSurface& out, Real moment[3]) {
  const Lattice& L = f.lattice;
  const int s = L.s;
  const int base[3] = {s * i, s * j, s * k};
  for_each_kuhn_tet(f, i, j, k, [&](int a, int b, int c, const int* v, const Real* p) {
    if (keep) {
      const int q = cut::a_fluid_vertex(p, 4);
      if (q < 0 || !keep->kept_vertex(a + (v[q] & 1), b + ((v[q] >> 1) & 1), c + (v[q] >> 2))) return;
    }
    Real xt[4][3];
    for (int n = 0; n < 4; ++n) {
      const int l[3] = {base[0] + a + (v[n] & 1), base[1] + b + ((v[n] >> 1) & 1), base[2] + c + (v[n] >> 2)};
      for (int e = 0; e < 3; ++e) xt[n][e] = L.coord(e, l[e]);
    }
    cut::add_tet_cut(xt, p, out.area_vector, out.area, moment);
  });
}

// The centroid from the moment, the cell's centre where there is no surface.
KOKKOS_INLINE_FUNCTION void set_centroid(const GridMetric& g, int i, int j, int k, const Real moment[3], CellSurface& out) {
  const int idx[3] = {i, j, k};
  for (int e = 0; e < 3; ++e) out.centroid[e] = out.area > 0 ? moment[e] / out.area : g.centre[e](idx[e]);
}

template <class Sampler>
KOKKOS_INLINE_FUNCTION CellSurface cell_surface(const Sampler& f, int i, int j, int k) {
  CellSurface out;
  Real moment[3] = {0, 0, 0};
  add_cell_polygons(f, i, j, k, nullptr, out, moment);
  set_centroid(f.lattice.g, i, j, k, moment, out);
  return out;
}


// Labels the fluid parts of cell (i, j, k) and picks the kept one (the largest by volume; the
// lower root on a tie). s <= kMaxSubdivisions (check_arguments).
template <class Sampler>
KOKKOS_INLINE_FUNCTION void label_fluid_parts(const Sampler& f, int i, int j, int k, FluidParts& out) {
  const int s = f.lattice.s, n = s + 1;
  const int base[3] = {s * i, s * j, s * k};
  out.n = n;
  for (int c = 0; c < n; ++c)
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const int v = out.vertex(a, b, c);
        out.parent[v] = cut::fluid(f(base[0] + a, base[1] + b, base[2] + c)) ? short(v) : short(-1);
      }
  for (int c = 0; c < n; ++c)
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const int v = out.vertex(a, b, c);
        if (out.parent[v] < 0) continue;
        for (int e = 1; e < 8; ++e) {
          const int a2 = a + (e & 1), b2 = b + ((e >> 1) & 1), c2 = c + (e >> 2);
          if (a2 >= n || b2 >= n || c2 >= n) continue;
          const int w = out.vertex(a2, b2, c2);
          if (out.parent[w] < 0) continue;
          const int rv = out.root(v), rw = out.root(w);
          if (rv < rw) out.parent[rw] = short(rv);
          if (rw < rv) out.parent[rv] = short(rw);
        }
      }
  // Each part's fluid volume, from the tetrahedra (each holds fluid of one part only).
  int roots[kMaxFluidParts];
  Real volume[kMaxFluidParts];
  int parts = 0;
  bool overflow = false;
  for_each_kuhn_tet(f, i, j, k, [&](int a, int b, int c, const int* v, const Real* p) {
    const int q = cut::a_fluid_vertex(p, 4);
    if (q < 0) return;
    const int r = out.root(out.vertex(a + (v[q] & 1), b + ((v[q] >> 1) & 1), c + (v[q] >> 2)));
    int slot = 0;
    while (slot < parts && roots[slot] != r) ++slot;
    if (slot == parts) {
      if (parts == kMaxFluidParts) {
        overflow = true;
        return;
      }
      roots[parts] = r;
      volume[parts++] = 0;
    }
    volume[slot] += cut::tet_fluid_fraction(p);
  });
  out.parts = overflow ? 1 : parts;
  out.kept = -1;
  Real best = -1;
  for (int m = 0; m < parts; ++m) {
    if (volume[m] > best || (volume[m] == best && roots[m] < out.kept)) {
      best = volume[m];
      out.kept = roots[m];
    }
  }
  // All Kuhn tetrahedra of a cell have equal volumes (cell_fluid_fraction). Used where parts > 1.
  out.kept_fraction = best / (6 * s * s * s);
  if (overflow) {  // left whole: every fluid vertex joins one part
    int first = -1;
    for (int v = 0; v < n * n * n; ++v)
      if (out.parent[v] >= 0) {
        if (first < 0) first = v;
        out.parent[v] = short(first);
      }
    out.kept = first;
  }
}


// Visits the fluid triangles of face (i, j, k) normal to d (the low face of cell (i, j, k)): for
// each of the 2 s^2 triangles with fluid, visit(frac, lo_kept, hi_kept, centroid) with frac its
// fluid area fraction, whether its fluid belongs to the kept part of the cell below (`lo`, the
// cell i - e_d) and of the cell above (`hi`, the cell (i, j, k)), and its vertex mean. A null
// FluidParts is a whole cell: everything kept.
template <class Sampler, class Visit>
KOKKOS_INLINE_FUNCTION void visit_face_triangles(const Sampler& f, int d, int i, int j, int k, const FluidParts* lo,
                                                 const FluidParts* hi, Visit&& visit) {
  const Lattice& L = f.lattice;
  const int s = L.s;
  int a1, a2;
  cut::face_axes(d, a1, a2);
  int lat[3] = {s * i, s * j, s * k};
  const int b1 = lat[a1], b2 = lat[a2];
  const int tri[2][3] = {{0, 1, 3}, {0, 2, 3}};  // the two triangles of a sub-face, along its diagonal
  for (int u = 0; u < s; ++u)
    for (int v = 0; v < s; ++v) {
      Real phi[4], x[4][3];
      for (int c = 0; c < 4; ++c) {
        lat[a1] = b1 + u + (c & 1);
        lat[a2] = b2 + v + (c >> 1);
        phi[c] = f(lat[0], lat[1], lat[2]);
        for (int e = 0; e < 3; ++e) x[c][e] = L.coord(e, lat[e]);
      }
      for (int t = 0; t < 2; ++t) {
        const Real p[3] = {phi[tri[t][0]], phi[tri[t][1]], phi[tri[t][2]]};
        const int q = cut::a_fluid_vertex(p, 3);
        if (q < 0) continue;
        const int c = tri[t][q];
        int local[3];
        local[a1] = u + (c & 1);
        local[a2] = v + (c >> 1);
        local[d] = s;
        const bool lo_kept = !lo || lo->kept_vertex(local[0], local[1], local[2]);
        local[d] = 0;
        const bool hi_kept = !hi || hi->kept_vertex(local[0], local[1], local[2]);
        Real centroid[3];
        for (int e = 0; e < 3; ++e) centroid[e] = (x[tri[t][0]][e] + x[tri[t][1]][e] + x[tri[t][2]][e]) / 3;
        visit(cut::triangle_fluid_fraction(p[0], p[1], p[2]), lo_kept, hi_kept, centroid);
      }
    }
}

// The open-area fraction of a face next to a divided cell: its triangles' fluid where both sides
// keep it.
template <class Sampler>
KOKKOS_INLINE_FUNCTION Real kept_face_aperture(const Sampler& f, int d, int i, int j, int k, const FluidParts* lo,
                                               const FluidParts* hi) {
  Real sum = 0;
  visit_face_triangles(f, d, i, j, k, lo, hi, [&](Real frac, bool lo_kept, bool hi_kept, const Real*) {
    if (lo_kept && hi_kept) sum += frac;
  });
  const int s = f.lattice.s;
  return Real(0.5) * sum / (s * s);
}

// The embedded surface of a cell next to (or itself) a divided cell: the cut polygons of its
// kept part, and the openings it keeps that the cell across does not, which are walls now (the
// body's normal into this cell). Their sum closes the kept part's polyhedron, so S still equals
// the aperture differences. `parts`: the number of fluid parts of every padded cell (> 1:
// divided); own, scratch: label storage.
template <class Sampler>
KOKKOS_INLINE_FUNCTION CellSurface kept_cell_surface(const Sampler& f, const IntView3& parts, int i, int j, int k,
                                                     FluidParts& own, FluidParts& scratch) {
  const Lattice& L = f.lattice;
  const int s = L.s;
  const int idx[3] = {i, j, k};
  const bool divided = parts(i, j, k) > 1;
  if (divided) label_fluid_parts(f, i, j, k, own);
  CellSurface out;
  Real moment[3] = {0, 0, 0};
  add_cell_polygons(f, i, j, k, divided ? &own : nullptr, out, moment);
  // The six faces: side 0 the low face (the cell across is below), 1 the high face.
  const int np[3] = {int(parts.extent(0)), int(parts.extent(1)), int(parts.extent(2))};
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      int nb[3] = {i, j, k};
      nb[d] += side ? 1 : -1;
      const bool across_divided = nb[d] >= 0 && nb[d] < np[d] && parts(nb[0], nb[1], nb[2]) > 1;
      if (!across_divided && !divided) continue;
      if (across_divided) label_fluid_parts(f, nb[0], nb[1], nb[2], scratch);
      const FluidParts* here = divided ? &own : nullptr;
      const FluidParts* there = across_divided ? &scratch : nullptr;
      int face[3] = {i, j, k};
      face[d] += side;
      int a1, a2;
      cut::face_axes(d, a1, a2);
      const Real triangle_area = Real(0.5) * L.g.width[a1](idx[a1]) * L.g.width[a2](idx[a2]) / (s * s);
      const Real into_cell = side ? Real(-1) : Real(1);
      visit_face_triangles(f, d, face[0], face[1], face[2], side ? here : there, side ? there : here,
                           [&](Real frac, bool lo_kept, bool hi_kept, const Real* centroid) {
                             const bool kept_here = side ? lo_kept : hi_kept, kept_there = side ? hi_kept : lo_kept;
                             if (!kept_here || kept_there) return;
                             const Real area = frac * triangle_area;
                             out.area_vector[d] += into_cell * area;
                             out.area += area;
                             for (int e = 0; e < 3; ++e) moment[e] += area * centroid[e];
                           });
    }
  set_centroid(L.g, i, j, k, moment, out);
  return out;
}

// Whether cell (i, j, k) or one of its six neighbours is divided: its fractions or surface follow
// from the kept parts.
KOKKOS_INLINE_FUNCTION bool next_to_divided(const IntView3& parts, int i, int j, int k) {
  if (parts(i, j, k) > 1) return true;
  const int np[3] = {int(parts.extent(0)), int(parts.extent(1)), int(parts.extent(2))};
  for (int d = 0; d < 3; ++d)
    for (int o = -1; o <= 1; o += 2) {
      int n[3] = {i, j, k};
      n[d] += o;
      if (n[d] >= 0 && n[d] < np[d] && parts(n[0], n[1], n[2]) > 1) return true;
    }
  return false;
}

// ---- The driver.

struct CutCellOptions {
  // s: sub-cells per cell and axis, 1 to kMaxSubdivisions. 1 samples phi at the cell corners
  // only; the error near edges and corners of the body falls as (h / s)^2 (docs/bodies.md has the
  // measured table).
  int subdivisions = 2;
  // Cells with 0 < fluid_fraction < this are "small" (docs/bodies.md, the small-cell problem).
  double small_cell_threshold = 0.1;
  // Also the centroids of the cut cells' fluid parts and of the faces' open parts
  // (CutCellGeometry::centroids), for the scalar transport's cut-cell stencils
  // (kernels/scalar_transport.hpp): 9 more fields, so only on request.
  bool centroids = false;
};


// One entry per interior cell that the body's surface crosses (including a fluid cell whose face
// lies on the body).
struct EmbeddedSurface {
  int size = 0;
  IndexList3 cell;          // padded (i, j, k)
  VectorList area_vector;   // S = integral of n dA, n out of the body into the fluid [m^2]
  View1 area;               // integral of dA [m^2]
  VectorList centroid;      // grid frame [m]
  IndexList3 merge_target;  // a small cell's partner for cell merging (the cell itself if not small)
};

struct CutCellGeometry {
  EmbeddedSurface surface;
  IntView3 surface_index;   // -1, or the cell's index in `surface` (interior cells only)
  CellField vof_fraction;   // fluid fraction floored at the small-cell threshold, for the explicit VOF update
  double body_volume = 0;   // m^3 over the interior cells: sum (1 - f) V (per span: divide by the y extent)
  double surface_area = 0;  // m^2, sum of `area`
  Real total_area_vector[3] = {0, 0, 0};  // sum of S: 0 for a body inside the domain (a closed surface)
  long cut_cells = 0;       // interior cells with 0 < f < 1
  long small_cells = 0;     // interior cells with 0 < f < threshold
  long divided_cells = 0;   // interior cells the body divides into separate fluid parts (each keeps its largest)
  double dropped_volume = 0;  // m^3 of fluid the divided cells gave up (counted in body_volume)
  long solid_cells = 0;     // interior cells with f = 0
  double small_cell_threshold = 0.1;
  int subdivisions = 1;
  // With CutCellOptions::centroids: cell[b] the fluid centroid's coordinate b (the centre of a
  // whole or solid cell), face[a][b] (b != a) the open part's centroid of the faces normal to a
  // (the centre of a whole or closed face). A divided cell's is that of all its fluid parts.
  kernels::CutCentroids centroids;
};

// fluid_fraction: a padded cell field; aperture: a padded face field (both overwritten, ghosts
// included: ghost cells get the geometry at their mirrored positions). Throws
// std::invalid_argument for fields of the wrong extents or bad options.
CutCellGeometry compute_cut_cells(const GridMetric& metric, const BodyShape& shape, const CellField& fluid_fraction,
                                  const FaceField& aperture, const CutCellOptions& options = {});

// The same for a closed triangulated surface given in grid coordinates (stl_surface.hpp): phi is
// computed on the host on the sampling lattice first (exact distance near the surface, the sign
// from ray parity elsewhere), which costs (s (n + 4) + 1)^3 doubles of memory.
CutCellGeometry compute_cut_cells(const GridMetric& metric, const TriangleMesh& mesh, const CellField& fluid_fraction,
                                  const FaceField& aperture, const CutCellOptions& options = {});

// The lattice the two drivers sample, for the STL path and for tests.
CutCellGeometry compute_cut_cells(const GridMetric& metric, const LatticeSampler& sampler,
                                  const CellField& fluid_fraction, const FaceField& aperture,
                                  const CutCellOptions& options = {});

// The largest difference between the geometry of the ghost layers beyond a periodic pair of
// sides (axis `axis`) and the cells and faces they wrap to (kernels::periodic_index): fluid
// fractions and apertures. The geometry is computed at every cell's own position, so a body that
// crosses a periodic side must itself repeat with the domain's period, or the seam's cells see
// another body than the other side's (solver/body_motion.cpp refuses it).
double periodic_mismatch(const GridMetric& metric, int axis, const CellField& fluid_fraction, const FaceField& aperture);

}  // namespace plunge::bodies
