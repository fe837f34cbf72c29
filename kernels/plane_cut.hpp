// A box cut by a plane: the exact volume fraction below it, and its inverse. Used for the
// undisturbed water of the far-field ghosts (kernels/boundary_fill.hpp) and the settled water of
// the balanced gravity weights (kernels/gravity_density.hpp).
#pragma once

#include "kernels/compat.hpp"
#include "kernels/types.hpp"

namespace plunge::kernels {

// Extents a_i = |n_i| w_i of a box of widths w along the unit normal n, sorted descending.
KOKKOS_INLINE_FUNCTION void plane_extents(const Real n[3], const Real w[3], Real a[3]) {
  for (int d = 0; d < 3; ++d) a[d] = kmath::abs(n[d]) * w[d];
  for (int p = 0; p < 2; ++p)
    for (int q = 0; q < 2 - p; ++q)
      if (a[q] < a[q + 1]) {
        const Real t = a[q];
        a[q] = a[q + 1];
        a[q + 1] = t;
      }
}

KOKKOS_INLINE_FUNCTION Real positive_cube(Real x) { return x > 0 ? x * x * x : Real(0); }
KOKKOS_INLINE_FUNCTION Real positive_square(Real x) { return x > 0 ? x * x : Real(0); }
KOKKOS_INLINE_FUNCTION Real positive_part(Real x) { return x > 0 ? x : Real(0); }

// Fraction of a box with extents a[0] >= a[1] >= a[2] >= 0 along the plane normal (a_i = |n_i| w_i)
// lying below n . x = u, with u measured from the box's lowest corner (0 <= u <= sum a), and its
// derivative d/du into `slope` (the cut's area over the volume, per unit of n). Inclusion-exclusion
// over the corners, reduced to 2D and 1D when the smaller extents vanish.
KOKKOS_INLINE_FUNCTION Real box_fraction_below(Real u, Real a0, Real a1, Real a2, Real& slope) {
  slope = 0;
  const Real total = a0 + a1 + a2;
  if (!(total > 0)) return Real(0.5);
  if (u <= 0) return Real(0);
  if (u >= total) return Real(1);
  const Real eps = Real(1e-6) * total;
  // The corner offsets u - (sum of a subset of the extents), each with its inclusion-exclusion sign.
  const Real corner[8] = {u, u - a0, u - a1, u - a2, u - a0 - a1, u - a0 - a2, u - a1 - a2, u - total};
  const Real sign[8] = {1, -1, -1, -1, 1, 1, 1, -1};
  if (a2 > eps) {
    Real cubes = 0, squares = 0;
    for (int c = 0; c < 8; ++c) {
      cubes += sign[c] * positive_cube(corner[c]);
      squares += sign[c] * positive_square(corner[c]);
    }
    slope = squares / (2 * a0 * a1 * a2);
    return cubes / (6 * a0 * a1 * a2);
  }
  if (a1 > eps) {  // the corners without a2: u, u - a0, u - a1, u - a0 - a1
    const int use[4] = {0, 1, 2, 4};
    Real squares = 0, parts = 0;
    for (int c : use) {
      squares += sign[c] * positive_square(corner[c]);
      parts += sign[c] * positive_part(corner[c]);
    }
    slope = parts / (a0 * a1);
    return squares / (2 * a0 * a1);
  }
  slope = 1 / a0;
  return u / a0;
}

KOKKOS_INLINE_FUNCTION Real box_fraction_below(Real u, Real a0, Real a1, Real a2) {
  Real slope;
  return box_fraction_below(u, a0, a1, a2, slope);
}

// Offset s of the plane n . (x - x_P) = s below which a box of widths w holds the fraction alpha
// of its volume (unit normal n). Ends: alpha <= 0 gives -half extent, alpha >= 1 +half extent.
// Newton's method on the monotone piecewise cubic, kept inside a bisection bracket: a handful of
// iterations where plain bisection took about 47 (it runs per interface cell in the PLIC face
// value and the balanced gravity weights).
KOKKOS_INLINE_FUNCTION Real settled_plane_offset(Real alpha, const Real n[3], const Real w[3]) {
  Real a[3];
  plane_extents(n, w, a);
  const Real total = a[0] + a[1] + a[2];
  if (alpha <= 0) return -Real(0.5) * total;
  if (alpha >= 1) return Real(0.5) * total;
  Real lo = 0, hi = total, u = alpha * total;
  for (int it = 0; it < 100 && hi - lo > Real(1e-14) * total; ++it) {
    Real slope;
    const Real r = box_fraction_below(u, a[0], a[1], a[2], slope) - alpha;
    if (r == 0) break;
    if (r < 0)
      lo = u;
    else
      hi = u;
    // Newton's step where it stays strictly inside the bracket; otherwise halve.
    Real next = slope > 0 ? u - r / slope : Real(0.5) * (lo + hi);
    if (!(next > lo && next < hi)) next = Real(0.5) * (lo + hi);
    if (kmath::abs(next - u) < Real(1e-15) * total) {
      u = next;
      break;
    }
    u = next;
  }
  return u - Real(0.5) * total;
}

// Fraction of a box of widths w below the plane n . (x - x_centre) = s (unit normal n).
KOKKOS_INLINE_FUNCTION Real box_fraction_below_plane(Real s, const Real n[3], const Real w[3]) {
  Real a[3];
  plane_extents(n, w, a);
  return box_fraction_below(s + Real(0.5) * (a[0] + a[1] + a[2]), a[0], a[1], a[2]);
}

}  // namespace plunge::kernels
