// The wall treatment of the k-omega model (issue 18; docs/turbulence.md, section 3) as point
// functions: the law of the wall for any first-cell y+ from the viscous sublayer to the log layer,
// the friction velocity that a near-wall velocity implies, and omega's wall value; and the
// kernel that applies them on the body's surface pieces (cut_cell_wall_values).
//
// On Cartesian cells at the paper's spacing the first water cell beside the helicopter sits near
// y+ = 1000 (the paper's y+ of 10 to 100 came from prism layers plunge does not have), and at a
// wedge's keel or a channel's wall-resolved grid near y+ = 1, so one law must serve both:
//  - U+ = y+ in the viscous sublayer, U+ = ln(E y+) / kappa in the log layer (kappa = 0.4187,
//    E = 9.793, the constants of Fluent's and STAR-CCM+'s wall functions), blended as Kader (1981)
//    does, U+ = exp(G) y+ + exp(1/G) ln(E y+) / kappa with G = -0.01 y+^4 / (1 + 5 y+);
//  - omega at the first cell, the viscous-sublayer value 6 nu / (beta_0 y^2) and the log-layer
//    value u* / (sqrt(beta*_0) kappa y) blended as sqrt(omega_vis^2 + omega_log^2) (Menter's
//    blending): each dominates where it holds.
#pragma once

#include "kernels/body_force.hpp"
#include "kernels/compat.hpp"
#include "kernels/momentum.hpp"
#include "kernels/types.hpp"

namespace plunge::kernels {

struct WallLaw {
  Real kappa = Real(0.4187);
  Real E = Real(9.793);
};

// U+ of the blended law at y+ >= 0.
KOKKOS_INLINE_FUNCTION Real wall_u_plus(Real y_plus, const WallLaw& law) {
  // Below 1e-3 the log law's weight exp(1/G) is exp(-1e14): the sublayer alone (and no log(0)).
  if (!(y_plus > Real(1e-3))) return y_plus;
  const Real y2 = y_plus * y_plus;
  const Real g = -Real(0.01) * y2 * y2 / (1 + 5 * y_plus);
  return kmath::exp(g) * y_plus + kmath::exp(1 / g) * kmath::log(law.E * y_plus) / law.kappa;
}

// The friction velocity u* [m/s] at which the law puts the speed `speed` [m/s] (parallel to the
// wall, relative to it) at the distance y [m] from the wall, in a fluid of kinematic viscosity nu
// [m^2/s]: the root of u* U+(y u* / nu) = speed, whose left side increases with u*. Bracketed
// by the sublayer's root u0 = sqrt(nu speed / y) (below it, since U+ <= y+) and speed / U+(y0+)
// with y0+ = y u0 / nu (above it, since the root's y+ is at least y0+ and U+ increases), then 48
// halvings of the bracket in log u*: relative error below 1e-12 for y+ up to 1e5.
KOKKOS_INLINE_FUNCTION Real friction_velocity(Real speed, Real y, Real nu, const WallLaw& law) {
  if (!(speed > 0) || !(y > 0) || !(nu > 0)) return 0;
  const Real u0 = kmath::sqrt(nu * speed / y);
  Real lo = kmath::log(u0), hi = kmath::log(speed / wall_u_plus(y * u0 / nu, law));
  if (!(hi > lo)) return u0;  // deep in the sublayer the two bounds meet
  for (int it = 0; it < 48; ++it) {
    const Real mid = Real(0.5) * (lo + hi), u = kmath::exp(mid);
    if (u * wall_u_plus(y * u / nu, law) > speed) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return kmath::exp(Real(0.5) * (lo + hi));
}

// omega at distance y from the wall [1/s], from the friction velocity u* and nu.
KOKKOS_INLINE_FUNCTION Real wall_omega(Real u_star, Real y, Real nu, Real beta0, Real beta_star0, const WallLaw& law) {
  const Real viscous = 6 * nu / (beta0 * y * y);
  const Real log_layer = u_star / (kmath::sqrt(beta_star0) * law.kappa * y);
  return kmath::sqrt(viscous * viscous + log_layer * log_layer);
}

// dU+/dy+ of the blended law (central difference, 1e-4 of y+ either side): 1 in the viscous
// sublayer, 1 / (kappa y+) in the log layer.
KOKKOS_INLINE_FUNCTION Real wall_u_plus_slope(Real y_plus, const WallLaw& law) {
  const Real h = Real(1e-4) * (y_plus > Real(1e-3) ? y_plus : Real(1e-3));
  const Real lo = y_plus - h > 0 ? y_plus - h : Real(0);
  return (wall_u_plus(y_plus + h, law) - wall_u_plus(lo, law)) / (y_plus + h - lo);
}

// "wall::values": for each wall sample n (the speed parallel to the wall relative to it, the
// distance from the wall, the kinematic viscosity), the friction velocity and omega's wall value:
// the form in which the wall kernels of the domain sides and the cut cells will call the law.
inline void wall_values(const View1& speed, const View1& distance, const View1& nu, Real beta0, Real beta_star0,
                        const WallLaw& law, const View1& u_star, const View1& omega) {
  const WallLaw w = law;
  Kokkos::parallel_for(
      "wall::values", Kokkos::RangePolicy<ExecSpace>(0, speed.extent(0)), KOKKOS_LAMBDA(int n) {
        const Real u = friction_velocity(speed(n), distance(n), nu(n), w);
        u_star(n) = u;
        omega(n) = wall_omega(u, distance(n), nu(n), beta0, beta_star0, w);
      });
}

// The body's wall function in cell fields: omega's wall value and k's production in the cells
// that sample the pieces (body_force.hpp, wall_sample; the DomainWallValues fields, so that the
// sources of kernels/k_omega.hpp treat both walls alike), and the wall friction the momentum
// predictor applies in the pieces' cut cells (kernels/momentum.hpp, WallFriction).
struct CutWallCells {
  CellField omega, production;  // as DomainWallValues' (the larger over the pieces sampled here)
  WallFriction friction;
};

// The wall function on the pieces of the embedded surface, per piece n (count entries).
struct CutWallValues {
  View1 u_star;          // friction velocity [m/s]
  View1 y_plus;          // u* d / nu at the sample
  View1 wall_viscosity;  // rho u*^2 d / |du_t| [Pa s]: the wall shear rho u*^2 for the loads
  View1 wetted_area;     // |S| where the sample holds water (alpha >= 0.5), else 0 [m^2]
};

// "wall::cut_cells": each piece's sample (kernels/body_force.hpp, wall_sample: the cut cell, or
// its neighbour off the wall when the cut cell is mostly solid) at distance d with tangential
// speed |du_t| relative to the wall; u* from the law there, y+ and the wall viscosity. A piece
// without a sample gets zeros (no wall shear).
// With `cell_out` (fields zeroed by the caller): the sample cell's omega wall value and k's
// production at the distance d, as on the domain walls (domain_wall_values), and the piece's
// wall friction rho u*^2 / |du_t,cut| |S| / V added to its cut cell's. Without the friction in the
// momentum predictor, whose staircase wall stress (mu + mu_t) u_P / h is some ln(E y+) times
// rho u*^2 once mu_t has its log-layer value, the pinned omega had raised the 1 mm wedge drop's
// a_zmax 2.8% over the laminar run's (commit 13089ce; docs/turbulence.md, section 3).
inline void cut_cell_wall_values(const GridMetric& metric, int count, const IndexList3& cells,
                                 const VectorList& area_vector, const VectorList& centroid, const FaceField& u,
                                 const FaceField& aperture, const CellField& rho, const CellField& mu,
                                 const CellField& alpha, const Frame& frame, int is_2d, const WallLaw& law, Real beta0,
                                 Real beta_star0, const CutWallValues& out, const CutWallCells& cell_out) {
  if (count == 0) return;
  const GridMetric g = metric;
  const Frame fr = frame;
  const WallLaw wl = law;
  const CutWallValues o = out;
  const CutWallCells c = cell_out;
  const bool in_cells = c.friction.coefficient.data() != nullptr;
  Kokkos::parallel_for(
      "wall::cut_cells", Kokkos::RangePolicy<ExecSpace>(0, count), KOKKOS_LAMBDA(int n) {
        WallSample w;
        o.u_star(n) = o.y_plus(n) = o.wall_viscosity(n) = o.wetted_area(n) = 0;
        if (!wall_sample(g, cells, area_vector, centroid, u, fr, is_2d, n, w, aperture)) return;
        const int i = w.idx[0], j = w.idx[1], k = w.idx[2];
        const Real r = rho(i, j, k), nu = mu(i, j, k) / r;
        const Real speed = kmath::sqrt(w.du_t[0] * w.du_t[0] + w.du_t[1] * w.du_t[1] + w.du_t[2] * w.du_t[2]);
        const Real us = friction_velocity(speed, w.d, nu, wl);
        o.u_star(n) = us;
        o.y_plus(n) = us * w.d / nu;
        // Still fluid (no shear): the laminar wall viscosity, which the limit u* -> 0 gives.
        o.wall_viscosity(n) = speed > 0 ? r * us * us * w.d / speed : mu(i, j, k);
        o.wetted_area(n) = alpha(i, j, k) >= Real(0.5) ? w.area : Real(0);
        if (!in_cells) return;
        Real slope = wall_u_plus_slope(o.y_plus(n), wl);
        slope = slope < 0 ? Real(0) : (slope > 1 ? Real(1) : slope);
        const Real omega_wall = wall_omega(us, w.d, nu, beta0, beta_star0, wl);
        const Real production = r * us * us * us * us / nu * slope * (1 - slope);
        Kokkos::atomic_fetch_max(&c.omega(i, j, k), omega_wall);
        Kokkos::atomic_fetch_max(&c.production(i, j, k), production);
        // The friction acts on the fluid against the wall, the piece's own cut cell, with the
        // speed of that cell's open faces (the shear rho u*^2 comes from the sample): with the
        // sample's cell instead (one cell off the wall where the cut cell is mostly solid), the
        // cut cell's fluid slid along the wall freely and the channel's U_b+ came 2.5% high
        // against 1.6% (tests/unit/test_channel.cpp).
        int t[3];
        for (int a = 0; a < 3; ++a) t[a] = cells(n, a);
        // A cut cell whose piece samples its neighbour (mostly solid) holds the sample's values
        // too: left to the resolved production mu_t S^2, whose strain beside the staircase's
        // closed faces exceeds the log layer's sqrt(beta*) omega, its k grew until diffusion held
        // it (k 50 against 3.3 along one wall of the rotated channel, mu_t 10 times the
        // other's; U_b+ -11% with the convection off, +1.9% with these values).
        if (t[0] != i || t[1] != j || t[2] != k) {
          Kokkos::atomic_fetch_max(&c.omega(t[0], t[1], t[2]), omega_wall);
          Kokkos::atomic_fetch_max(&c.production(t[0], t[1], t[2]), production);
        }
        const Real xs[3] = {centroid(n, 0), centroid(n, 1), centroid(n, 2)};
        Real du_t[3];
        tangential_velocity(u, aperture, t, xs, w.normal, fr, is_2d, du_t);
        const Real cut_speed = kmath::sqrt(du_t[0] * du_t[0] + du_t[1] * du_t[1] + du_t[2] * du_t[2]);
        const Real friction = (cut_speed > 0 && speed > 0 ? r * us * us / cut_speed : mu(i, j, k) / w.d) * w.area /
                              (g.width[0](t[0]) * g.width[1](t[1]) * g.width[2](t[2]));
        Kokkos::atomic_add(&c.friction.coefficient(t[0], t[1], t[2]), friction);
        for (int a = 0; a < 3; ++a)
          Kokkos::atomic_add(&c.friction.normal[a](t[0], t[1], t[2]), friction * w.normal[a]);
      });
}


// The wall function on the domain's no-slip sides (docs/turbulence.md, section 3), in cell
// fields: omega and production hold the wall values in the cells beside such a side (0 in every
// other cell); viscosity holds the wall viscosity in the side's first ghost layer (the cell
// beside the wall's mirror image), the place the momentum predictor reads it from
// (kernels/momentum.hpp, add_diffusion: the wall edge's viscosity is the mean of two interior
// and two ghost cells, so a ghost value 2 mu_w - mu_P gives the edge mu_w).
struct DomainWallValues {
  CellField omega;       // omega's wall value [1/s]
  CellField production;  // k's production [Pa/s]: (tau_w - mu du/dy) du/dy with the law's du/dy
  CellField viscosity;   // rho u*^2 y / |u_t| [Pa s], at the ghost beside the wall cell
};

// "wall::domain_side": the values of one no-slip side (2 axis + high) in its boundary cells,
// added to those other sides have put there (a cell in a corner of two walls takes the larger
// omega and the sum of the productions). y is half the cell's width along the axis, |u_t| the
// speed parallel to the side at the cell's centre (the mean of the faces about it: the domain's
// walls are at rest, as the no-slip ghosts have it, kernels/boundary_fill.hpp). The production
// is the turbulent shear stress times the strain of the law: with the total stress tau_w across
// the cell, (tau_w - mu du/dy) du/dy, du/dy = (u*^2 / nu) dU+/dy+; it vanishes in the viscous
// sublayer and is rho u*^3 / (kappa y) in the log layer, where the cell's mu_t S^2 from the
// resolved gradient u_P / y would be about ln(E y+)^2 times too large.
inline void domain_wall_values(const GridMetric& metric, int side, const FaceField& u, const CellField& rho,
                               const CellField& mu, const CellField& fluid_fraction, Real beta0, Real beta_star0,
                               const WallLaw& law, int is_2d, const DomainWallValues& out) {
  const GridMetric g = metric;
  const WallLaw wl = law;
  const DomainWallValues o = out;
  const int d = side / 2, high = side % 2;
  // The boundary cells along the side, over the padded extent of the other axes: a wall edge of
  // the momentum predictor beside another side reads a ghost of this side's ghost layer (the
  // corner), which must hold the wall viscosity too (across a periodic seam it is the cell at the
  // other end's; without it the two faces of a 2-cell periodic row saw walls 4-fold apart). The
  // ghost cells' values follow from the ghost velocities and properties the boundary fills set.
  IndexBox box;
  for (int a = 0; a < 3; ++a) {
    box.begin[a] = 0;
    box.end[a] = g.n[a] + 2 * g.ng;
  }
  box.begin[d] = high ? g.ng + g.n[d] - 1 : g.ng;
  box.end[d] = box.begin[d] + 1;
  const bool has_fraction = fluid_fraction.data() != nullptr;
  Kokkos::parallel_for(
      "wall::domain_side", policy(box), KOKKOS_LAMBDA(int i, int j, int k) {
        if (has_fraction && fluid_fraction(i, j, k) <= 0) return;
        const int idx[3] = {i, j, k};
        Real speed2 = 0;
        for (int a = 0; a < 3; ++a) {
          if (a == d || (is_2d && a == 1)) continue;
          const int ai = a == 0, aj = a == 1, ak = a == 2;
          const Real ut = Real(0.5) * (u[a](i, j, k) + u[a](i + ai, j + aj, k + ak));
          speed2 += ut * ut;
        }
        const Real speed = kmath::sqrt(speed2), y = Real(0.5) * g.width[d](idx[d]);
        const Real r = rho(i, j, k), nu = mu(i, j, k) / r;
        const Real us = friction_velocity(speed, y, nu, wl);
        const Real y_plus = us * y / nu;
        Real slope = wall_u_plus_slope(y_plus, wl);
        slope = slope < 0 ? Real(0) : (slope > 1 ? Real(1) : slope);
        const Real w = wall_omega(us, y, nu, beta0, beta_star0, wl);
        o.omega(i, j, k) = w > o.omega(i, j, k) ? w : o.omega(i, j, k);
        o.production(i, j, k) += r * us * us * us * us / nu * slope * (1 - slope);
        const int gi = i - (d == 0) * (high ? -1 : 1), gj = j - (d == 1) * (high ? -1 : 1),
                  gk = k - (d == 2) * (high ? -1 : 1);
        // Still fluid (no shear): the laminar wall viscosity, which the limit u* -> 0 gives.
        o.viscosity(gi, gj, gk) = speed > 0 ? r * us * us * y / speed : mu(i, j, k);
      });
}

// "wall::domain_ghost_viscosity": the effective viscosity's first ghost layer beyond a no-slip
// side set to 2 mu_w - mu_eff of the cell inside, so that the wall edge's mean is mu_w (see
// DomainWallValues).
inline void domain_wall_ghost_viscosity(const GridMetric& metric, int side, const CellField& wall_viscosity,
                                        const CellField& mu_eff) {
  const GridMetric g = metric;
  const int d = side / 2, high = side % 2;
  IndexBox box;  // the ghost layer, over the padded extent of the other axes (domain_wall_values)
  for (int a = 0; a < 3; ++a) {
    box.begin[a] = 0;
    box.end[a] = g.n[a] + 2 * g.ng;
  }
  box.begin[d] = high ? g.ng + g.n[d] : g.ng - 1;
  box.end[d] = box.begin[d] + 1;
  const int s = high ? -1 : 1;  // from the ghost to the cell inside
  Kokkos::parallel_for(
      "wall::domain_ghost_viscosity", policy(box), KOKKOS_LAMBDA(int i, int j, int k) {
        const Real inside = mu_eff(i + s * (d == 0), j + s * (d == 1), k + s * (d == 2));
        mu_eff(i, j, k) = 2 * wall_viscosity(i, j, k) - inside;
      });
}

// The largest and the wetted-area mean y+ over the wetted pieces (0, 0 with none wetted).
struct YPlus {
  Real max = 0, mean = 0;
};
inline YPlus wetted_y_plus(int count, const CutWallValues& v) {
  YPlus out;
  if (count == 0) return out;
  const CutWallValues o = v;
  Real m = 0;
  Kokkos::parallel_reduce(
      "wall::y_plus_max", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(int n, Real& acc) {
        if (o.wetted_area(n) > 0 && o.y_plus(n) > acc) acc = o.y_plus(n);
      },
      Kokkos::Max<Real>(m));
  Sums<2> sums;
  Kokkos::parallel_reduce(
      "wall::y_plus_mean", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(int n, Sums<2>& acc) {
        acc[0] += o.wetted_area(n) * o.y_plus(n);
        acc[1] += o.wetted_area(n);
      },
      Kokkos::Sum<Sums<2>>(sums));
  out.max = m;
  out.mean = sums[1] > 0 ? sums[0] / sums[1] : Real(0);
  return out;
}

}  // namespace plunge::kernels
