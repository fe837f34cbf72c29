// The modified Logvinovich model of wedge entry (analysis/logvinovich.hpp): its constant-speed
// force against Wagner's flat-plate limit and Zhao & Faltinsen's similarity solution, and its
// free fall against its own constant-speed force at the start.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/logvinovich.hpp"
#include "analysis/theory.hpp"

using namespace plunge::analysis;

TEST(Logvinovich, ConstantSpeedForceTendsToWagnersAsTheDeadriseVanishes) {
  // Wagner (1932): F = rho pi c dc/dt V with c = (pi/2) V t / tan(beta), so
  // F / (rho V^3 t) = pi^3 / (4 tan^2 beta). The model's extra terms (the body's shape in the
  // potential, the squared velocity) are of relative order tan(beta) and vanish with beta. The
  // deficit must shrink as beta does and be below 1% at 0.25 deg (it is 0.73% there, 1.34% at
  // 0.5 deg, 2.44% at 1 deg: linear in beta, as the model's expansion says).
  double previous = 1;
  for (double deg : {1.0, 0.5, 0.25}) {
    const double tb = std::tan(deg_to_rad(deg));
    const double ratio = logvinovich_constant_speed_force_coefficient(deg_to_rad(deg)) * tb * tb / (pi * pi * pi / 4);
    EXPECT_LT(ratio, 1.0) << deg;
    EXPECT_LT(1 - ratio, previous) << deg;
    previous = 1 - ratio;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(Logvinovich, ConstantSpeedForceAt30DegreesIsNearTheSimilaritySolution) {
  // Zhao & Faltinsen (1993), the fully nonlinear similarity solution at 30 deg:
  // F / (rho V^3 t) = 14.4 (docs/validation.md). The model is asymptotic, not exact: it gives
  // 15.09 (+4.8%). The bound, 8%, is that of an asymptotic model at this angle; it still catches
  // a wrong term: with the constant -V^2/2 of the pressure replaced by -(V^2/2) tan^2/(1 + tan^2),
  // a variant printed in some derivations, the coefficient is 17.1 (+19%), and without the body's
  // shape in the potential 17.8 (+24%).
  const double coefficient = logvinovich_constant_speed_force_coefficient(deg_to_rad(30));
  EXPECT_NEAR(coefficient / 14.4, 1.0, 0.08);
  // Momentum theory with the paper's pile-up fit (gamma = 1.197 at 30 deg) gives 13.5: the model
  // and the paper's theory agree on the constant-speed force to within 12%.
  const double gamma = paper_pile_up_fit(deg_to_rad(30));
  EXPECT_NEAR(pi * gamma * gamma / std::pow(std::tan(deg_to_rad(30)), 2), 13.5, 0.05);
}

TEST(Logvinovich, FreeFallStartsWithTheConstantSpeedForce) {
  // While the added mass is a small fraction of the body's mass the body barely slows, so the
  // deceleration is the constant-speed force over the mass: a = C rho v0^2 h / M. Checked where
  // the keel has gone 0.1 mm into the water (the Wagner added mass is then 1e-3 of M).
  const double beta = deg_to_rad(20), mass = 4.6842, v0 = 5.5, rho = 1000;
  const std::vector<LogvinovichSample> s = logvinovich_free_fall(beta, mass, v0, rho, 2e-4, 4000);
  const double c = logvinovich_constant_speed_force_coefficient(beta);
  bool checked = false;
  for (const LogvinovichSample& x : s)
    if (x.h >= 1e-4) {
      EXPECT_NEAR(x.a / (c * rho * x.v * x.v * x.h / mass), 1.0, 1e-3);
      EXPECT_NEAR(x.t, x.h / v0, 1e-3 * x.t);
      checked = true;
      break;
    }
  EXPECT_TRUE(checked);
  // The samples reach h_end and the velocity only falls.
  ASSERT_GE(s.back().h, 2e-4);
  for (size_t n = 1; n < s.size(); ++n) EXPECT_LE(s[n].v, s[n - 1].v);
  EXPECT_NEAR(velocity_at_depth(s, 1e-4), v0, 1e-3 * v0);
}

TEST(Logvinovich, RefusesImpossibleInput) {
  EXPECT_THROW(logvinovich_free_fall(0.0, 1.0, 1.0, 1000, 0.01), std::invalid_argument);
  EXPECT_THROW(logvinovich_free_fall(0.3, -1.0, 1.0, 1000, 0.01), std::invalid_argument);
  EXPECT_THROW(logvinovich_free_fall(0.3, 1.0, 0.0, 1000, 0.01), std::invalid_argument);
  EXPECT_THROW(logvinovich_free_fall(0.3, 1.0, 1.0, 1000, 0.0), std::invalid_argument);
}
