// The modified Logvinovich model (MLM) of wedge water entry (Korobkin 2004, "Analytical models of
// water impact", Eur. J. Appl. Math. 15, 821-838): a second theory beside the paper's momentum
// theory (theory.hpp), for bodies whose speed changes a lot during the impact.
//
// Why a second theory. Momentum theory, (M + m_a) v = M v0 with one added mass m_a, makes the
// slamming force (v dm_a/dt) and the inertia of the water (m_a dv/dt) share that m_a. The paper's
// pile-up coefficient gamma (1.266 at 20 deg) is fitted to peak accelerations, where the slamming
// term dominates. Once the added mass is several times the body's, the inertia term dominates, and
// the water's inertia is that of the wetted wedge, which the fitted gamma does not describe.
// The MLM keeps the two apart (docs/analysis.md, "The modified Logvinovich model").
//
// The model, for a symmetric wedge of deadrise beta, keel h below the undisturbed level, moving
// down at hd = dh/dt with hdd = d2h/dt2 (gravity off):
//   - wetted half-width from Wagner's condition, c = (pi/2) h / tan(beta);
//   - the body's surface potential, Wagner's flat-plate potential carried to the body surface by
//     one Taylor term, phi = -hd (sqrt(c^2 - x^2) + f(x) - h), f(x) = |x| tan(beta);
//   - Bernoulli's equation on the body surface, with the velocity from phi's tangential
//     derivative and the body's normal velocity:
//       p / rho = hdd (sqrt(c^2 - x^2) + f - h) + hd c dc/dt / sqrt(c^2 - x^2)
//                 - hd^2 / 2 - (hd^2 / 2) x^2 / ((c^2 - x^2)(1 + f'^2));
//   - the force is the integral of p where p > 0 (the model's pressure falls to minus infinity at
//     the contact points; the water there is in the jet, not on the body).
// The force is linear in hdd except through where p changes sign, so the body's equation
// M hdd = -F(h, hd, hdd) is solved for hdd by Newton's method at each stage of an RK4 step.
//
// Checks (tests/analysis/test_logvinovich.cpp): at constant speed the force tends to Wagner's
// pi^3 rho V^3 t / (4 tan^2 beta) as beta -> 0, and at 30 deg it gives F / (rho V^3 t) = 15.09,
// 4.8% above Zhao & Faltinsen's similarity solution (14.4).
#pragma once

#include <vector>

namespace plunge::analysis {

// Vertical force per metre of span on a symmetric wedge (beta in radians, keel depth h >= 0,
// hd > 0 downward, hdd its rate), upward positive [N/m].
double logvinovich_wedge_force(double beta, double h, double hd, double hdd, double rho);

// F / (rho V^3 t) at constant speed V (independent of V and t for a wedge).
double logvinovich_constant_speed_force_coefficient(double beta);

struct LogvinovichSample {
  double t = 0;      // s after first contact
  double h = 0;      // keel depth [m]
  double v = 0;      // downward velocity [m/s]
  double a = 0;      // deceleration -dv/dt [m/s^2]
};

// The free fall of a symmetric wedge of mass M (kg/m, the whole body) that touches the water at
// v0 (downward, gravity off), until the keel reaches h_end. `steps` RK4 steps.
std::vector<LogvinovichSample> logvinovich_free_fall(double beta, double mass, double v0, double rho,
                                                     double h_end, int steps = 4000);

// The acceleration peak of that free fall: the sample of largest deceleration. The run goes on
// to three times momentum theory's z* with gamma = 1 (the deepest of the pile-ups in use), so the
// peak lies inside it.
struct LogvinovichPeak {
  double a_zmax = 0, z_star = 0, vz_star = 0, t_star = 0;
};
LogvinovichPeak logvinovich_peak(double beta, double mass, double v0, double rho);

// The velocity of that free fall when the keel is at depth h (linear between samples; h within
// the samples' range).
double velocity_at_depth(const std::vector<LogvinovichSample>& samples, double h);

}  // namespace plunge::analysis
