// The global moving mesh (issue 6): still water seen from a grid that translates or pitches must
// stay still. These check u - u_grid in the fluxes, the omega x u term, gravity and the
// undisturbed free surface rotated into grid axes, and the far-field conditions.
#include "tests/unit/moving_mesh_cases.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>

using namespace plunge;
using namespace plunge::solver;

using plunge::validation::max_velocity_over_run;
using plunge::validation::moving_still_water;
using plunge::validation::pitching_still_water;

TEST(MovingMesh, GalileanInvarianceHorizontal) {
  // Moving towards +x: an inlet ahead (x_hi) and below, outlets behind (x_lo) and on top.
  const double worst = max_velocity_over_run(
      moving_still_water("velocity = [0.5, 0.0, 0.0]",
                         "x_lo = \"pressure_outlet\"\nx_hi = \"velocity_inlet\"\nz_lo = \"velocity_inlet\"\n"
                         "z_hi = \"pressure_outlet\"",
                         0.2));
  std::cout << "[ moving mesh ] horizontal 0.5 m/s: max |u| = " << worst << " m/s\n";
  EXPECT_LT(worst, 1e-4);  // issue 6: still water stays still, max |u| below 1e-4 m/s
}

TEST(MovingMesh, GalileanInvarianceVertical) {
  // Moving down 0.2 m/s for 0.2 s: the free surface rises 4 cm in the grid, far from the top.
  const double worst = max_velocity_over_run(
      moving_still_water("velocity = [0.0, 0.0, -0.2]",
                         "x_lo = \"velocity_inlet\"\nx_hi = \"velocity_inlet\"\nz_lo = \"velocity_inlet\"\n"
                         "z_hi = \"pressure_outlet\"",
                         0.2));
  std::cout << "[ moving mesh ] vertical 0.2 m/s: max |u| = " << worst << " m/s\n";
  EXPECT_LT(worst, 1e-4);  // issue 6
}


TEST(MovingMesh, PitchingFrameTermsWithTheInterfaceHeldLevel) {
  // The rotation case (0.5 rad/s for 0.2 s) with the interface held at the still-water
  // level as the grid turns ([solver] vof = "undisturbed"): what is left tests the omega x u term,
  // the rotated gravity with its balanced face weights, and the rotated far field, without HRIC's
  // transport error (long.MovingMeshLong.PitchingGridKeepsStillWaterStill has the transport too).
  // The bound, 1e-3 m/s; with the arithmetic mean as the gravity face density the air
  // takes 0.32 m/s here.
  const std::string text = pitching_still_water(40, "vof = \"undisturbed\"");
  const double worst = max_velocity_over_run(text);
  std::cout << "[ moving mesh ] pitching 0.5 rad/s, interface held level: max |u| = " << worst << " m/s\n";
  EXPECT_LT(worst, 1e-3);
  const double arithmetic = max_velocity_over_run(text + "gravity_density = \"arithmetic\"\n");
  std::cout << "[ moving mesh ] the same with arithmetic-mean gravity weights: max |u| = " << arithmetic << " m/s\n";
  EXPECT_GT(arithmetic, 1e-2);  // the imbalance the line average removes
}

TEST(MovingMesh, PitchingGridKeepsStillWaterStillWithPlic) {
  // The rotation case with the VOF transported, on 80^2 cells (5 mm) with steps of at most
  // 5e-4 s, and the geometric PLIC face value: HRIC's tail behind the sliding interface moves the
  // water at 1e-2 m/s and more, on every grid (long.MovingMeshLong.PitchingGridKeepsStillWaterStill
  // has the grid sequence of both). The bound, 1e-3 m/s.
  const std::string text = pitching_still_water(80, "vof_scheme = \"plic\"", 5e-4);
  const double worst = max_velocity_over_run(text);
  std::cout << "[ moving mesh ] pitching 0.5 rad/s, PLIC, 80^2 cells: max |u| = " << worst << " m/s\n";
  EXPECT_LT(worst, 1e-3);
}
