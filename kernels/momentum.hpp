// Momentum predictor on the MAC grid (eq 6 of the paper, laminar part plus mu_t):
//   (c0 u + c1 u^n + c2 u^{n-1}) / dt + (u_adv . grad) u
//       = -(1/rho_f) dp/dx_c + (1/rho_f) div(mu (grad u + grad u^T))_c + g_c
// for each velocity component c on its own faces.
//  - Time: BDF2 with variable-step coefficients c0, c1, c2 (BDF1 on the first step), on the
//    velocity history of the mass the face holds now: where the VOF step added water to the
//    face's volume, that water's velocity is mixed into the history (add_time_history).
//  - Convection: second-order upwind (three-point one-sided difference on the non-uniform grid)
//    by deferred correction on an implicit first-order upwind part, so the implicit operator is
//    an M-matrix and the sweeps converge for any Courant number; in advective form, or with the
//    k-omega model's wall friction on a body in flux form (add_flux_convection).
//  - Diffusion: central, full stress form; the part on u_c itself (d/dx_a (mu du_c/dx_a), with
//    2 mu along c) is implicit, the transpose part d/dx_a (mu du_a/dx_c), a != c, explicit.
//  - rho_f is the arithmetic mean of the two cells the face separates, the same face density as
//    in the pressure equation, so a hydrostatic state is an exact discrete equilibrium.
//  - Implicit under-relaxation (Patankar): a_P / lambda and (1 - lambda)/lambda a_P u^k added.
// The system is solved matrix-free by red-black Gauss-Seidel sweeps: the coefficients of a row
// are recomputed in each sweep (cheaper than storing seven arrays per component).
#pragma once

#include "kernels/grid_metric.hpp"
#include "kernels/projection.hpp"

namespace plunge::kernels {

// The wall friction of the body's cut-cell wall under the k-omega model's wall function
// (kernels/wall_function.hpp, cut_cell_wall_values), per cut cell: the shear rho u*^2 of the law
// on the true area |S| of the cell's pieces, a force per volume -K (u - u_wall)_t. It
// replaces the staircase's wall edges (add_diffusion), whose stress (mu + mu_t) u_P / h is some
// ln(E y+) times rho u*^2 once mu_t has its log-layer value, and which see the wall a whole cell
// away whatever the cut (docs/turbulence.md, section 3).
struct WallFriction {
  CellField coefficient;  // K: the sum over the cell's pieces of rho u*^2 / |du_t| |S| / V [kg/(m^3 s)]
  CellField normal[3];    // the same sum with each term times the piece's unit normal n_a
};

struct MomentumInputs {
  GridMetric g;
  FaceField uk;    // latest outer iterate: advecting velocity and explicit terms
  FaceField un;    // u^n
  FaceField unm1;  // u^{n-1}
  CellField rho, mu, p;
  CellField rho_old;      // density at t^n (before this step's VOF update); empty: no remap of the history
  Real gravity[3];        // in grid axes [m/s^2]
  // A periodic flow's driving mean pressure gradient [Pa/m], grid axes: the uniform force -G per
  // volume beside the periodic pressure's own gradient.
  Real mean_pressure_gradient[3] = {0, 0, 0};
  FaceField rho_g;        // face weights rho_g,f (kernels/gravity_density.hpp); empty: rho_f
  FaceField aperture;     // open-area fraction of the faces (cut cells); empty: all open
  WallFriction wall_friction;  // empty: the staircase's wall edges (laminar)
  // The convection in flux form (add_flux_convection) instead of the advective form
  // (add_convection): set with the wall friction (k-omega with a body).
  int flux_convection = 0;
  Frame frame;            // motion of the mesh: convection uses u - u_grid, rotation adds omega x u
  Real c0, c1, c2;        // BDF coefficients
  Real inv_dt;
  Real relax;             // implicit under-relaxation factor in (0, 1]
  int is_2d;              // skip the y direction (one cell in y)
};

struct MomentumRow {
  Real ap;
  Real anb[6];  // minus and plus neighbour along x, y, z
  Real src;
};

// Value of component c at (i, j, k) shifted by `o` along axis a.
KOKKOS_INLINE_FUNCTION Real at(const View3& v, int i, int j, int k, int a, int o) {
  return v(i + (a == 0) * o, j + (a == 1) * o, k + (a == 2) * o);
}

// Density at the u_c point (i, j, k): the mean of the two cells the face separates (the rows are
// interior faces, with the ghosts filled; poisson.hpp's face_density<D> also takes boundary faces).
KOKKOS_INLINE_FUNCTION Real mean_face_density(const CellField& rho, int c, int i, int j, int k) {
  return 0.5 * (rho(i, j, k) + rho(i - (c == 0), j - (c == 1), k - (c == 2)));
}

// Whether the u_c face shifted by `o` along axis a lies inside a body (aperture 0). Such a face
// holds the body's velocity (projection.hpp, enforce_closed_faces), which is a wall value, not an
// upwind value: no water is carried out of the wall.
KOKKOS_INLINE_FUNCTION bool closed_face(const MomentumInputs& in, int c, int i, int j, int k, int a, int o) {
  return in.aperture.x.data() && at(in.aperture[c], i, j, k, a, o) <= 0;
}

// Distance from the u_c point at index idx along axis a to its neighbour on side s (-1, +1), and
// the control-volume width along a.
KOKKOS_INLINE_FUNCTION Real neighbour_distance(const GridMetric& g, int c, int a, int idx, int s) {
  if (a == c) return s < 0 ? g.width[a](idx - 1) : g.width[a](idx);
  return s < 0 ? g.centre[a](idx) - g.centre[a](idx - 1) : g.centre[a](idx + 1) - g.centre[a](idx);
}
KOKKOS_INLINE_FUNCTION Real cv_width(const GridMetric& g, int c, int a, int idx) {
  return a == c ? g.centre_distance(a, idx) : g.width[a](idx);
}

// Absolute velocity component a at the u_c point (i, j, k).
KOKKOS_INLINE_FUNCTION Real velocity_at_face(const MomentumInputs& in, int c, int a, int i, int j, int k) {
  if (a == c) return at(in.uk[c], i, j, k, 0, 0);
  // Mean of the four u_a faces around the u_c point: faces idx_a, idx_a + 1 of the cells
  // idx_c - 1 and idx_c.
  const View3& ua = in.uk[a];
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  const int ai = (a == 0), aj = (a == 1), ak = (a == 2);
  return 0.25 * (ua(i, j, k) + ua(i + ai, j + aj, k + ak) + ua(i - ci, j - cj, k - ck) +
                 ua(i - ci + ai, j - cj + aj, k - ck + ak));
}

// d(phi)/dx from three points on one side (P, its upwind neighbour U at distance h1, and UU at
// h1 + h2 from P), second order on a non-uniform grid; `dir` is +1 when U lies at lower index.
KOKKOS_INLINE_FUNCTION Real one_sided_derivative(Real fp, Real fu, Real fuu, Real h1, Real h2, Real dir) {
  const Real d = fp * (2 * h1 + h2) / (h1 * (h1 + h2)) - fu * (h1 + h2) / (h1 * h2) + fuu * h1 / (h2 * (h1 + h2));
  return dir * d;
}

// The velocity that the heavier fluid flowing into the u_c control volume at (i, j, k) carries:
// the mean of the neighbouring u_c values over the volume's faces with inflow from a denser
// neighbour, weighted by (rho_nb - rho_f) times the inflow velocity relative to the mesh. The
// face velocities are those of the control volume's faces (at the cell centres along c, and the
// mean of two u_a faces across), not of the u_c point: the face ahead of a water front may be at
// rest while the water flows into its volume. r: the u_c point. Adds the weights to `weight` and
// the weighted velocities to `weighted_velocity`.
KOKKOS_INLINE_FUNCTION void inflow_velocity(const MomentumInputs& in, int c, int i, int j, int k, Real rho_f,
                                            const Real r[3], Real& weight, Real& weighted_velocity) {
  const int idx[3] = {i, j, k};
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  for (int a = 0; a < 3; ++a) {
    if (in.is_2d && a == 1) continue;
    const int ai = (a == 0), aj = (a == 1), ak = (a == 2);
    const Real mesh = in.frame.velocity_at(r, a);
    for (int s = -1; s <= 1; s += 2) {
      if (closed_face(in, c, i, j, k, a, s)) continue;
      Real v;  // velocity along a through the control volume's face on side s, relative to the mesh
      if (a == c) {
        v = 0.5 * (at(in.uk[c], i, j, k, a, 0) + at(in.uk[c], i, j, k, a, s));
      } else {
        const int o = s > 0 ? 1 : 0;
        const View3& ua = in.uk[a];
        v = 0.5 * (ua(i + o * ai, j + o * aj, k + o * ak) + ua(i - ci + o * ai, j - cj + o * aj, k - ck + o * ak));
      }
      const Real inflow = -s * (v - mesh);  // > 0: into the volume
      if (inflow <= 0) continue;
      const Real rho_nb = mean_face_density(in.rho, c, i + ai * s, j + aj * s, k + ak * s);
      const Real w = kmath::fmax(Real(0), rho_nb - rho_f) * inflow / cv_width(in.g, c, a, idx[a]);
      weight += w;
      weighted_velocity += w * at(in.uk[c], i, j, k, a, s);
    }
  }
}

// The parts of a row, each adding its terms to `row` (in the order momentum_row calls them, which
// fixes the order of the floating-point sums). r: the u_c point; idx: its indices.

// Rotation of the axes: d u / dt seen in grid axes gains omega x u (u absolute), explicit.
KOKKOS_INLINE_FUNCTION void add_rotation(const MomentumInputs& in, int c, int i, int j, int k, MomentumRow& row) {
  const Frame& f = in.frame;
  const int b = (c + 1) % 3, d = (c + 2) % 3;
  if (f.angular_velocity[b] != 0 || f.angular_velocity[d] != 0) {
    const Real ub = (in.is_2d && b == 1) ? Real(0) : velocity_at_face(in, c, b, i, j, k);
    const Real ud = (in.is_2d && d == 1) ? Real(0) : velocity_at_face(in, c, d, i, j, k);
    row.src -= f.angular_velocity[b] * ud - f.angular_velocity[d] * ub;
  }
}

// Convection along axis a: implicit upwind, explicit second-order-upwind correction from u^k.
// hm, hp: distances to the neighbours below and above along a.
KOKKOS_INLINE_FUNCTION void add_convection(const MomentumInputs& in, int c, int a, int i, int j, int k,
                                           const int idx[3], const Real r[3], Real hm, Real hp, MomentumRow& row) {
  const View3& u = in.uk[c];
  const Real vel = velocity_at_face(in, c, a, i, j, k) - in.frame.velocity_at(r, a);
  const Real up = at(u, i, j, k, a, 0);
  // Next to a cut-cell wall (the upwind face inside the body) the convection along a is dropped,
  // as a finite-volume balance would have it: the wall face carries no flux, and the water comes
  // from the other axes. Taking the body's velocity as the upwind value instead acts as a drag
  // of 1.5 u^2/h on the first fluid face along a slanted wall (about 4e4 m/s^2 for a 5 m/s jet
  // on 1 mm cells), which tore a wedge's jet off the wall at its root (docs/validation.md). With
  // the second upwind face in the body, the scheme falls back to first order.
  // s: the upwind side (-1 below, +1 above along a), h: the distance to the upwind face.
  const int s = vel > 0 ? -1 : 1;
  if (vel != 0 && !closed_face(in, c, i, j, k, a, s)) {
    const Real h = s < 0 ? hm : hp, speed = kmath::abs(vel);
    row.ap += speed / h;
    row.anb[2 * a + (s > 0)] += speed / h;
    if (!closed_face(in, c, i, j, k, a, 2 * s)) {
      const Real hh = neighbour_distance(in.g, c, a, idx[a] + s, s);
      const Real fu = at(u, i, j, k, a, s);
      const Real sou = one_sided_derivative(up, fu, at(u, i, j, k, a, 2 * s), h, hh, -s);
      row.src -= vel * (sou - Real(-s) * (up - fu) / h);
    }
  }
}

// The convection in flux form, with the wall friction of the k-omega model (flux_convection). The
// advective form above, with the terms whose upwind face lies in the body dropped, is not a
// momentum balance beside a wall slanted to the grid: at the rising floor of a channel 10 degrees
// to the grid the dropped -u_z du/dz (u_z = U sin theta, du/dz the wall layer's steep profile) is
// a force along the wall of order u_z u_P / h, which ran that channel away to 100 m/s once its
// wall layer was right (docs/turbulence.md, section 3). The flux form,
//   (1/V) sum_f F_f (u_f - u_P) = (1/V) sum_{inflow f} |F_f| (u_P - u_nb,f) + deferred correction,
// with F_f the mesh-relative volume fluxes of the u_c control volume's faces (half the two
// pressure cells' face fluxes, apertures included: they sum to 0 as the cells' balances do) and
// V the control volume's (the same volume as every other term of the row, so that the
// face terms cancel in the sum over the rows as the pressure's do), moves momentum and makes none.
// It holds on every row: with the flux form beside the wall only, the seam between the forms
// made momentum as the advective form does (the channel: U_b+ +58%). Water that reaches a
// control volume through a face whose u_c point lies in the body (it crossed a corner of the
// staircase) brings the velocity it had when it entered that point's volume (passed_velocity), not
// the body's, which would act as a drag of 1.5 u^2 / h (the reason the advective form drops such
// terms, docs/validation.md). The face values are second-order upwind, deferred as in
// add_convection; first order where the second upwind point lies in the body.

// The mesh-relative volume flux through face (i, j, k) of the cells along axis a [m^3/s]
// (projection.hpp, face_volume_flux).
KOKKOS_INLINE_FUNCTION Real face_flux_at(const MomentumInputs& in, int a, int i, int j, int k) {
  Real r[3];
  in.g.point(a, i, j, k, r);
  const Real open = in.aperture.x.data() ? in.aperture[a](i, j, k) : Real(1);
  return open * face_area(in.g, a, i, j, k) * (in.uk[a](i, j, k) - in.frame.velocity_at(r, a));
}

// The volume flux along +a through the u_c control volume's face on side s (-1, +1) along axis a:
// along c the mean of the two c-faces of the cell that face lies in (the cell above the u_c point
// for s = +1, below it for s = -1), across (a != c) the mean of the a-faces on side s of the two
// cells the u_c point separates.
KOKKOS_INLINE_FUNCTION Real control_volume_flux(const MomentumInputs& in, int c, int a, int i, int j, int k, int s) {
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  if (a == c) return Real(0.5) * (face_flux_at(in, c, i, j, k) + face_flux_at(in, c, i + s * ci, j + s * cj, k + s * ck));
  const int ai = (a == 0), aj = (a == 1), ak = (a == 2), o = s > 0 ? 1 : 0;
  return Real(0.5) * (face_flux_at(in, a, i + o * ai, j + o * aj, k + o * ak) +
                      face_flux_at(in, a, i - ci + o * ai, j - cj + o * aj, k - ck + o * ak));
}

// The velocity u_c of the water leaving the control volume of the u_c point q, which lies in the
// body: the inflow-weighted mean of q's open neighbours that flow into it; `fallback` where none
// does.
KOKKOS_INLINE_FUNCTION Real passed_velocity(const MomentumInputs& in, int c, int qi, int qj, int qk, Real fallback) {
  Real w = 0, wu = 0;
  for (int b = 0; b < 3; ++b) {
    if (in.is_2d && b == 1) continue;
    for (int t = -1; t <= 1; t += 2) {
      const Real inflow = -t * control_volume_flux(in, c, b, qi, qj, qk, t);
      if (!(inflow > 0) || closed_face(in, c, qi, qj, qk, b, t)) continue;
      w += inflow;
      wu += inflow * at(in.uk[c], qi, qj, qk, b, t);
    }
  }
  return w > 0 ? wu / w : fallback;
}

KOKKOS_INLINE_FUNCTION void add_flux_convection(const MomentumInputs& in, int c, int i, int j, int k, const int idx[3],
                                                MomentumRow& row) {
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  const Real volume = Real(0.5) * (in.g.volume(i - ci, j - cj, k - ck) + in.g.volume(i, j, k));
  const View3& u = in.uk[c];
  const Real up = at(u, i, j, k, 0, 0);
  for (int a = 0; a < 3; ++a) {
    if (in.is_2d && a == 1) continue;
    const int ai = (a == 0), aj = (a == 1), ak = (a == 2);
    for (int s = -1; s <= 1; s += 2) {
      const Real out = s * control_volume_flux(in, c, a, i, j, k, s);  // > 0: out of the volume
      if (out == 0) continue;
      const Real rate = kmath::abs(out) / volume;
      // From the u_c point on side s, and from this one, to the face between them: the face lies
      // midway along c, on a cell face across.
      const Real to_face_nb = a == c ? Real(0.5) * neighbour_distance(in.g, c, a, idx[a], s)
                                     : Real(0.5) * in.g.width[a](idx[a] + s);
      const Real to_face_p = a == c ? to_face_nb : Real(0.5) * in.g.width[a](idx[a]);
      if (out < 0) {  // inflow from side s: u_f = u_U + (u_U - u_UU) (x_f - x_U) / (x_U - x_UU)
        row.ap += rate;
        if (closed_face(in, c, i, j, k, a, s)) {
          row.src += rate * passed_velocity(in, c, i + s * ai, j + s * aj, k + s * ak, up);
          continue;
        }
        row.anb[2 * a + (s > 0)] += rate;
        if (!closed_face(in, c, i, j, k, a, 2 * s)) {
          const Real fu = at(u, i, j, k, a, s), fuu = at(u, i, j, k, a, 2 * s);
          row.src += rate * (fu - fuu) * to_face_nb / neighbour_distance(in.g, c, a, idx[a] + s, s);
        }
      } else if (!closed_face(in, c, i, j, k, a, -s)) {  // outflow: u_f from this point's side
        row.src -= rate * (up - at(u, i, j, k, a, -s)) * to_face_p / neighbour_distance(in.g, c, a, idx[a], -s);
      }
    }
  }
}

// Where the wall friction takes the cut-cell wall's shear (add_wall_friction), the staircase's
// own wall stresses are dropped: the viscosity between the u_c point and a neighbour face along a
// that lies inside the body is 0. Across (a != c) that is the wall edge's shear; along (a == c)
// a riser's normal stress 2 (mu + mu_t) u_P / h^2, a drag some hundred times the driving gradient
// of a channel 10 degrees to the grid (docs/turbulence.md, section 3).
KOKKOS_INLINE_FUNCTION void drop_wall_stresses(const MomentumInputs& in, int c, int i, int j, int k, int a, Real& mu_m,
                                               Real& mu_p) {
  if (!in.wall_friction.coefficient.data()) return;
  if (closed_face(in, c, i, j, k, a, 1)) mu_p = 0;
  if (closed_face(in, c, i, j, k, a, -1)) mu_m = 0;
}

// Diffusion of u_c along axis a, with the viscosities at the two faces of the u_c control volume;
// the part on u_c itself implicit, the transpose part d/dx_a (mu du_a/dx_c), a != c, explicit.
// w: the control volume's width along a.
KOKKOS_INLINE_FUNCTION void add_diffusion(const MomentumInputs& in, int c, int a, int i, int j, int k,
                                          const int idx[3], Real inv_rho, Real hm, Real hp, Real w, MomentumRow& row) {
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  Real mu_m, mu_p;
  if (a == c) {
    // Cell centres on either side: normal stress 2 mu du_c/dx_c (the transpose part included).
    mu_m = 2 * (in.mu(i - ci, j - cj, k - ck));
    mu_p = 2 * (in.mu(i, j, k));
    drop_wall_stresses(in, c, i, j, k, a, mu_m, mu_p);
  } else {
    const int ai = (a == 0), aj = (a == 1), ak = (a == 2);
    // Edges: the mean of the four cells around each.
    mu_p = 0.25 * (in.mu(i, j, k) + in.mu(i - ci, j - cj, k - ck) + in.mu(i + ai, j + aj, k + ak) +
                   in.mu(i - ci + ai, j - cj + aj, k - ck + ak));
    mu_m = 0.25 * (in.mu(i, j, k) + in.mu(i - ci, j - cj, k - ck) + in.mu(i - ai, j - aj, k - ak) +
                   in.mu(i - ci - ai, j - cj - aj, k - ck - ak));
    drop_wall_stresses(in, c, i, j, k, a, mu_m, mu_p);
    // Transpose part, explicit: du_a/dx_c on the same two edges.
    const View3& ua = in.uk[a];
    const Real dc = in.g.centre_distance(c, idx[c]);
    const Real grad_p = (ua(i + ai, j + aj, k + ak) - ua(i - ci + ai, j - cj + aj, k - ck + ak)) / dc;
    const Real grad_m = (ua(i, j, k) - ua(i - ci, j - cj, k - ck)) / dc;
    row.src += inv_rho * (mu_p * grad_p - mu_m * grad_m) / w;
  }
  const Real dm = inv_rho * mu_m / (hm * w), dp = inv_rho * mu_p / (hp * w);
  row.ap += dm + dp;
  row.anb[2 * a] += dm;
  row.anb[2 * a + 1] += dp;
}

// The cut-cell wall's friction (WallFriction) on the u_c point between the cells idx_c - 1 and
// idx_c: each cell's force K V goes to its two faces along c in proportion to their apertures (a
// closed face, whose velocity is the wall's, takes none), divided by the control volume; the
// tangential part of u - u_wall, (1 - n_c^2) (u_c - u_wall,c) - n_c sum_{a != c} n_a (u_a -
// u_wall,a), is implicit in u_c and explicit in the other components, with n the cells'
// friction-weighted mean normal.
KOKKOS_INLINE_FUNCTION void add_wall_friction(const MomentumInputs& in, int c, int i, int j, int k, const int idx[3],
                                              Real inv_rho, const Real r[3], MomentumRow& row) {
  const WallFriction& f = in.wall_friction;
  if (!f.coefficient.data()) return;
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  const Real cv = in.g.centre_distance(c, idx[c]);
  Real kf = 0, kn[3] = {0, 0, 0};
  for (int side = 0; side < 2; ++side) {  // the cell below the point (0) and above it (1)
    const int ii = i - ci * (1 - side), jj = j - cj * (1 - side), kk = k - ck * (1 - side);
    const Real kc = f.coefficient(ii, jj, kk);
    if (!(kc > 0)) continue;
    Real share = Real(0.5);
    if (in.aperture.x.data()) {
      const Real lo = in.aperture[c](ii, jj, kk), hi = in.aperture[c](ii + ci, jj + cj, kk + ck);
      share = lo + hi > 0 ? (side == 0 ? hi : lo) / (lo + hi) : Real(0);
    }
    const Real weight = share * in.g.width[c](idx[c] - 1 + side) / cv;
    kf += weight * kc;
    for (int a = 0; a < 3; ++a) kn[a] += weight * f.normal[a](ii, jj, kk);
  }
  if (!(kf > 0)) return;
  const Real norm = kmath::sqrt(kn[0] * kn[0] + kn[1] * kn[1] + kn[2] * kn[2]);
  Real n[3] = {0, 0, 0};
  if (norm > 0)
    for (int a = 0; a < 3; ++a) n[a] = kn[a] / norm;
  Real cross = 0;  // sum over a != c of n_a (u_a - u_wall,a) at the point
  for (int a = 0; a < 3; ++a) {
    if (a == c || (in.is_2d && a == 1) || n[a] == 0) continue;
    cross += n[a] * (velocity_at_face(in, c, a, i, j, k) - in.frame.velocity_at(r, a));
  }
  const Real tangential = 1 - n[c] * n[c];
  row.ap += inv_rho * kf * tangential;
  row.src += inv_rho * kf * (tangential * in.frame.velocity_at(r, c) + n[c] * cross);
}

// Time: BDF2 on the velocity history of the mass the face holds now. Where the VOF step added
// mass (rho^{n+1} > rho^n), the share D = (rho^{n+1} - rho^n) / rho^{n+1} arrived from the
// denser neighbours flowing in, with their velocity u_in (inflow_velocity, from the latest
// iterate), so the history is remapped,
// u^m -> (1 - D) u^m + D u_in, as a momentum balance has it. Without the remap the advective form
// moves the velocity by the Courant number per step while HRIC moves the water by about a cell
// in three: a face the water front reached kept most of the air's velocity for several steps,
// the front lagged the water behind it, and a wedge's thin jet piled up at its head into a
// blob that curled off the wall (docs/validation.md). The diagonal (c0 / dt, set by
// momentum_row) is unchanged; with one fluid or a falling density, D = 0.
KOKKOS_INLINE_FUNCTION void add_time_history(const MomentumInputs& in, int c, int i, int j, int k, Real rho_f,
                                             Real inv_rho, const Real r[3], MomentumRow& row) {
  Real history = in.c1 * at(in.un[c], i, j, k, 0, 0) + in.c2 * at(in.unm1[c], i, j, k, 0, 0);
  const Real gain = in.rho_old.data() ? kmath::fmax(Real(0), rho_f - mean_face_density(in.rho_old, c, i, j, k)) * inv_rho : Real(0);
  if (gain > 0) {
    Real w_in = 0, wu_in = 0;
    inflow_velocity(in, c, i, j, k, rho_f, r, w_in, wu_in);
    if (w_in > 0) history = (1 - gain) * history - gain * in.c0 * wu_in / w_in;
  }
  row.src -= history * in.inv_dt;
}

// Pressure gradient (the periodic part and the driving mean) and gravity (with the balanced
// weights rho_g,f / rho_f when given).
KOKKOS_INLINE_FUNCTION void add_pressure_and_gravity(const MomentumInputs& in, int c, int i, int j, int k,
                                                     const int idx[3], Real inv_rho, MomentumRow& row) {
  const int ci = (c == 0), cj = (c == 1), ck = (c == 2);
  const Real weight = in.rho_g.x.data() ? in.rho_g[c](i, j, k) * inv_rho : Real(1);
  row.src += -inv_rho * ((in.p(i, j, k) - in.p(i - ci, j - cj, k - ck)) / in.g.centre_distance(c, idx[c]) +
                         in.mean_pressure_gradient[c]) +
             weight * in.gravity[c];
}

// Implicit under-relaxation (Patankar): a_P / lambda, and (1 - lambda)/lambda a_P u^k in the source.
KOKKOS_INLINE_FUNCTION void relax_row(const MomentumInputs& in, int c, int i, int j, int k, MomentumRow& row) {
  if (in.relax < 1) {
    const Real ap_relaxed = row.ap / in.relax;
    row.src += (ap_relaxed - row.ap) * at(in.uk[c], i, j, k, 0, 0);
    row.ap = ap_relaxed;
  }
}

KOKKOS_INLINE_FUNCTION MomentumRow momentum_row(const MomentumInputs& in, int c, int i, int j, int k) {
  const int idx[3] = {i, j, k};
  const Real rho_f = mean_face_density(in.rho, c, i, j, k);
  const Real inv_rho = 1 / rho_f;
  MomentumRow row;
  row.ap = in.c0 * in.inv_dt;
  row.src = 0;  // the time term's history part follows the convection (it needs the inflow)
  for (int s = 0; s < 6; ++s) row.anb[s] = 0;
  Real r[3];
  in.g.point(c, i, j, k, r);
  add_rotation(in, c, i, j, k, row);
  if (in.flux_convection) add_flux_convection(in, c, i, j, k, idx, row);
  for (int a = 0; a < 3; ++a) {
    if (in.is_2d && a == 1) continue;
    const Real hm = neighbour_distance(in.g, c, a, idx[a], -1);
    const Real hp = neighbour_distance(in.g, c, a, idx[a], +1);
    if (!in.flux_convection) add_convection(in, c, a, i, j, k, idx, r, hm, hp, row);
    add_diffusion(in, c, a, i, j, k, idx, inv_rho, hm, hp, cv_width(in.g, c, a, idx[a]), row);
  }
  add_wall_friction(in, c, i, j, k, idx, inv_rho, r, row);
  add_time_history(in, c, i, j, k, rho_f, inv_rho, r, row);
  add_pressure_and_gravity(in, c, i, j, k, idx, inv_rho, row);
  relax_row(in, c, i, j, k, row);
  return row;
}

KOKKOS_INLINE_FUNCTION Real row_update(const MomentumRow& row, const View3& x, int i, int j, int k) {
  Real sum = row.src;
  for (int a = 0; a < 3; ++a) {
    sum += row.anb[2 * a] * at(x, i, j, k, a, -1) + row.anb[2 * a + 1] * at(x, i, j, k, a, 1);
  }
  return sum / row.ap;
}

// One red-black Gauss-Seidel half sweep over the faces of `box` with (i + j + k) % 2 == colour.
inline void momentum_sweep(const MomentumInputs& inputs, int c, const IndexBox& box, const View3& x, int colour) {
  const MomentumInputs in = inputs;
  Kokkos::parallel_for(
      "momentum::rbgs_sweep", policy(box), KOKKOS_LAMBDA(int i, int j, int k) {
        if (((i + j + k) & 1) != colour) return;
        const MomentumRow row = momentum_row(in, c, i, j, k);
        x(i, j, k) = row_update(row, x, i, j, k);
      });
}

// Max-norm of the scaled residual (a_P x - sum a_nb x_nb - src) / a_P over the box [m/s].
inline Real momentum_residual(const MomentumInputs& inputs, int c, const IndexBox& box, const View3& x) {
  const MomentumInputs in = inputs;
  Real r = 0;
  Kokkos::parallel_reduce(
      "momentum::residual", policy(box),
      KOKKOS_LAMBDA(int i, int j, int k, Real& acc) {
        const MomentumRow row = momentum_row(in, c, i, j, k);
        const Real res = kmath::abs(row_update(row, x, i, j, k) - x(i, j, k));
        acc = res > acc ? res : acc;
      },
      Kokkos::Max<Real>(r));
  return r;
}

}  // namespace plunge::kernels

namespace plunge::kernels {

// Signed residual a_P x - sum a_nb x_nb - src of every row in the box: with x = u^n = u^k this
// is the discrete (u . grad) u - (1/rho) div(tau) - (1/rho) grad p ... of the predictor (the
// time terms cancel), which the consistency test compares with its exact value.
inline void momentum_row_residual(const MomentumInputs& inputs, int c, const IndexBox& box, const View3& x,
                                  const View3& out) {
  const MomentumInputs in = inputs;
  Kokkos::parallel_for(
      "momentum::row_residual", policy(box), KOKKOS_LAMBDA(int i, int j, int k) {
        const MomentumRow row = momentum_row(in, c, i, j, k);
        out(i, j, k) = row.ap * (x(i, j, k) - row_update(row, x, i, j, k));
      });
}

}  // namespace plunge::kernels
