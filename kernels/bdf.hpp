// The variable-step second-order backward difference (BDF2) of the paper's second-order implicit
// time stepping: du/dt at t^{n+1} ~ (c0 u^{n+1} + c1 u^n + c2 u^{n-1}) / dt, dt = t^{n+1} - t^n.
// One definition for the flow (the momentum equation's time term, the pressure correction's c0/dt)
// and the rigid body (bodies/rigid_body.hpp), whose velocity update must use the same derivative
// as the fluid that answers it (docs/bodies.md, section 5). No Kokkos: the host integrator uses it.
#pragma once

namespace plunge::kernels {

struct BdfCoefficients {
  double c0 = 1, c1 = -1, c2 = 0;  // the first step of a run: backward Euler

  // With w = dt / dt_previous: c0 = (1 + 2w) / (1 + w), c1 = -(1 + w), c2 = w^2 / (1 + w);
  // c0 + c1 + c2 = 0 (a constant has no derivative) and the rule is exact for a quadratic.
  static BdfCoefficients for_step(double dt, double dt_previous, bool first) {
    BdfCoefficients b;
    if (!first) {
      const double w = dt / dt_previous;
      b.c0 = (1 + 2 * w) / (1 + w);
      b.c1 = -(1 + w);
      b.c2 = w * w / (1 + w);
    }
    return b;
  }
};

}  // namespace plunge::kernels
