// The wall treatment of the k-omega model (issue 18; docs/turbulence.md, section 4) as point
// functions: the law of the wall for any first-cell y+ from the viscous sublayer to the log layer,
// the friction velocity that a near-wall velocity implies, and omega's wall value.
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

#include "kernels/compat.hpp"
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

}  // namespace plunge::kernels
