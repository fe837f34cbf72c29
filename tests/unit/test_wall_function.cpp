// The k-omega model's wall treatment (kernels/wall_function.hpp, issue 18): the blended law of the
// wall, its inversion for the friction velocity over the y+ the cases meet (1 to 5000), and
// omega's blended wall value.
#include "kernels/k_omega.hpp"
#include "kernels/wall_function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace plunge;

TEST(WallFunction, TheBlendedLawIsTheSublayerAndTheLogLawAtItsEnds) {
  const kernels::WallLaw law;
  // y+ <= 0.5: U+ = y+ (the log law's weight exp(1/G) is below exp(-1e3) there).
  for (double yp : {0.0, 1e-4, 0.1, 0.5}) EXPECT_NEAR(kernels::wall_u_plus(yp, law), yp, 1e-3 * yp) << yp;
  // y+ >= 300: the log law ln(E y+) / kappa within 1e-4 (exp(G) y+ vanishes, exp(1/G) > 0.9999).
  for (double yp : {300.0, 1000.0, 5000.0}) {
    const double log_law = std::log(law.E * yp) / law.kappa;
    EXPECT_NEAR(kernels::wall_u_plus(yp, law), log_law, 1e-4 * log_law) << yp;
  }
  // The buffer layer lies below both (Kader's blend), and U+ increases throughout.
  double last = 0;
  for (double yp = 0.01; yp < 1e4; yp *= 1.05) {
    const double u = kernels::wall_u_plus(yp, law);
    EXPECT_GT(u, last) << yp;
    EXPECT_LE(u, yp) << yp;
    last = u;
  }
  // The DNS of Lee and Moser (Re_tau = 1000) beside the law at y+ = 30, 100, 300: the law of the
  // wall with these constants is within 3% of it there.
  const double yp[] = {30, 100, 300}, dns[] = {13.45, 16.45, 19.32};
  for (int m = 0; m < 3; ++m) EXPECT_NEAR(kernels::wall_u_plus(yp[m], law), dns[m], 0.03 * dns[m]) << yp[m];
}

TEST(WallFunction, FrictionVelocityInvertsTheLawFromTheSublayerToTheLogLayer) {
  const kernels::WallLaw law;
  const double nu = 1.0e-6, y = 5e-4;  // water, the first cell centre of a 1 mm grid
  double worst = 0;
  for (double yp : {0.2, 1.0, 5.0, 11.0, 30.0, 100.0, 1000.0, 5000.0}) {
    const double u_star = yp * nu / y, speed = u_star * kernels::wall_u_plus(yp, law);
    const double found = kernels::friction_velocity(speed, y, nu, law);
    worst = std::fmax(worst, std::fabs(found / u_star - 1));
  }
  std::cout << "[ wall function ] largest relative error of u* over y+ = 0.2 to 5000: " << worst << "\n";
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(kernels::friction_velocity(0.0, y, nu, law), 0.0);  // no slip speed, no shear
}

TEST(WallFunction, OmegaAtTheWallIsEachLayersValueWhereThatLayerHolds) {
  const kernels::WallLaw law;
  const kernels::KOmegaConstants c;
  const double nu = 1.0e-6;
  // The log-layer value over the sublayer's is y+ beta_0 / (6 sqrt(beta*_0) kappa) = 0.0955 y+,
  // so the blend exceeds the larger by 4.6e-7 at y+ = 0.01 and by 5.5e-5 at y+ = 1000.
  // y+ = 0.01: 6 nu / (beta_0 y^2).
  {
    const double y = 1e-5, u_star = 0.01 * nu / y;
    const double viscous = 6 * nu / (c.beta0 * y * y);
    EXPECT_NEAR(kernels::wall_omega(u_star, y, nu, c.beta0, c.beta_star0, law), viscous, 1e-6 * viscous);
  }
  // y+ = 1000: u* / (sqrt(beta*_0) kappa y) dominates.
  {
    const double y = 1e-3, u_star = 1000 * nu / y;
    const double log_layer = u_star / (std::sqrt(c.beta_star0) * law.kappa * y);
    EXPECT_NEAR(kernels::wall_omega(u_star, y, nu, c.beta0, c.beta_star0, law), log_layer, 1e-4 * log_layer);
  }
}

TEST(WallFunction, TheWallKernelGivesThePointFunctionsValues) {
  // kernels::wall_values over samples from the sublayer to the log layer equals the point
  // functions called on the host (the same code: bit for bit on the host backend).
  const kernels::WallLaw law;
  const kernels::KOmegaConstants c;
  const int n = 4;
  const double speeds[n] = {1e-4, 1e-2, 0.5, 5.0};
  View1 speed("speed", n), distance("distance", n), nu("nu", n), u_star("u_star", n), omega("omega", n);
  auto hs = Kokkos::create_mirror_view(speed);
  for (int m = 0; m < n; ++m) hs(m) = speeds[m];
  Kokkos::deep_copy(speed, hs);
  Kokkos::deep_copy(distance, 5e-4);
  Kokkos::deep_copy(nu, 1e-6);
  kernels::wall_values(speed, distance, nu, c.beta0, c.beta_star0, law, u_star, omega);
  auto hu = Kokkos::create_mirror_view_and_copy(HostSpace(), u_star);
  auto hw = Kokkos::create_mirror_view_and_copy(HostSpace(), omega);
  for (int m = 0; m < n; ++m) {
    const double u = kernels::friction_velocity(speeds[m], 5e-4, 1e-6, law);
    EXPECT_EQ(hu(m), u) << m;
    EXPECT_EQ(hw(m), kernels::wall_omega(u, 5e-4, 1e-6, c.beta0, c.beta_star0, law)) << m;
  }
}
