// Geometric (PLIC) face value of the volume fraction: an option beside HRIC for flows where an
// algebraic scheme's smearing matters (docs/hric.md, "PLIC").
//
// In the donor cell C the interface is a plane (piecewise-linear interface calculation) with
// Youngs' normal, m = -grad alpha / |grad alpha| from the node-averaged Green-Gauss gradient
// (kernels/green_gauss.hpp: the 27-point weighting of Youngs, 1982), and the offset s that holds
// the cell's alpha below it, m . (x - x_C) < s (kernels/plane_cut.hpp, exact for a box). The
// face value is the water fraction of the slab the flux sweeps out of C in the sub-step: the part
// of C next to the face, of width |F| dt / A along the face normal. A plane is transported
// exactly by a uniform flow normal to it; HRIC, by contrast, leaves a tail of partly filled
// cells behind an interface that crosses the cells slowly and obliquely (the pitching grid of
// docs/validation.md).
//
// The slab ignores the corner fluxes of an unsplit scheme (first order in the transverse
// Courant number), and the FCT limiter of kernels/vof.hpp keeps the result in [0, 1] and
// conservative, as for HRIC. Cells cut by a body (fluid fraction below 1) keep the HRIC value:
// the plane would have to be fitted to the fluid part of the cell, and the jet root of a wedge
// is where HRIC was validated.
#pragma once

#include "kernels/plane_cut.hpp"
#include "kernels/projection.hpp"
#include "kernels/vof.hpp"

namespace plunge::kernels {

// Water fraction of the slab of width `width` at the high (side > 0) or low (side < 0) end along
// axis d of a box of widths w, cut by the plane m . (x - x_centre) = s (water below, unit m).
KOKKOS_INLINE_FUNCTION Real plic_slab_fraction(Real s, const Real m[3], const Real w[3], int d, int side,
                                               Real width) {
  Real slab[3] = {w[0], w[1], w[2]};
  slab[d] = kmath::fmin(width, w[d]);
  // The slab's centre sits (w_d - width)/2 from the box centre, towards the face.
  const Real shift = (side > 0 ? Real(0.5) : Real(-0.5)) * (w[d] - slab[d]);
  return box_fraction_below_plane(s - m[d] * shift, m, slab);
}

// PLIC face value for the donor cell C (indices c) and the face normal to axis d on its `side`,
// for a swept width `width`, with the normal taken from the gradient at cell n (C itself, or the
// boundary cell next to a ghost donor); returns alpha_C where there is no plane (one phase, or no
// gradient).
KOKKOS_INLINE_FUNCTION Real plic_face_value(const int c[3], const int n[3], int d, int side, Real width,
                                            const GridMetric& g, const CellField& alpha, const CellVector& grad,
                                            Real tolerance) {
  const Real a = alpha(c[0], c[1], c[2]);
  if (!is_interface_cell(a, tolerance)) return a;
  const Real gx = grad.x(n[0], n[1], n[2]), gy = grad.y(n[0], n[1], n[2]), gz = grad.z(n[0], n[1], n[2]);
  const Real norm = kmath::sqrt(gx * gx + gy * gy + gz * gz);
  if (!(norm > 0)) return a;
  const Real m[3] = {-gx / norm, -gy / norm, -gz / norm};
  const Real w[3] = {g.width[0](c[0]), g.width[1](c[1]), g.width[2](c[2])};
  const Real s = settled_plane_offset(a, m, w);
  return plic_slab_fraction(s, m, w, d, side, width);
}

// Antidiffusive part A = F dt (alpha_f - alpha_C) [m^3] with the PLIC face value; the HRIC one in
// cells cut by a body. Boundary faces take PLIC too (upwind there smears an interface that slides
// along an open side, the largest error of the pitching grid): on inflow the donor is the ghost,
// which holds the far-field alpha, with the normal of the boundary cell next to it.
KOKKOS_INLINE_FUNCTION Real plic_antidiffusive_water(int d, int i, int j, int k, const GridMetric& g,
                                                     const CellField& alpha, const View3& flux,
                                                     const CellField& outflow_rate, const CellVector& grad,
                                                     const CellField& fluid_fraction, Real dt, Real tolerance,
                                                     const HricParams& p) {
  const int m = d == 0 ? i : (d == 1 ? j : k);
  const Real f = flux(i, j, k);
  if (f == 0) return 0;
  const int di = d == 0, dj = d == 1, dk = d == 2;
  // Donor: the low-side cell for a flux along +axis, leaving through its high face.
  const int c[3] = {f > 0 ? i - di : i, f > 0 ? j - dj : j, f > 0 ? k - dk : k};
  const bool boundary = m == g.ng || m == g.ng + g.n[d];
  const bool ghost_donor = (m == g.ng && f > 0) || (m == g.ng + g.n[d] && f < 0);
  // The cell whose gradient gives the normal: the donor, or across the face from a ghost donor.
  const int step = ghost_donor ? (f > 0 ? 1 : -1) : 0;
  const int nc[3] = {c[0] + step * di, c[1] + step * dj, c[2] + step * dk};
  if (fluid_fraction(nc[0], nc[1], nc[2]) < 1)
    return boundary ? Real(0) : hric_antidiffusive_water(d, i, j, k, g, alpha, flux, outflow_rate, grad, dt, p);
  const Real width = kmath::abs(f) * dt / face_area(g, d, i, j, k);
  const Real a_c = alpha(c[0], c[1], c[2]);
  return f * dt * (plic_face_value(c, nc, d, f > 0 ? 1 : -1, width, g, alpha, grad, tolerance) - a_c);
}

// "vof::plic_flux": A on the faces normal to axis d (box: Grid::faces(d)).
inline void plic_flux(int d, const IndexBox& faces, const GridMetric& metric, const CellField& alpha,
                      const View3& flux, const CellField& outflow_rate, const CellVector& grad,
                      const CellField& fluid_fraction, Real dt, Real tolerance, const HricParams& params,
                      const View3& antidiffusive) {
  const GridMetric g = metric;
  const HricParams p = params;
  const CellVector gr = grad;
  Kokkos::parallel_for(
      "vof::plic_flux", policy(faces), KOKKOS_LAMBDA(int i, int j, int k) {
        antidiffusive(i, j, k) =
            plic_antidiffusive_water(d, i, j, k, g, alpha, flux, outflow_rate, gr, fluid_fraction, dt, tolerance, p);
      });
}

}  // namespace plunge::kernels
