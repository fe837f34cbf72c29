// The Yettou drop on 4 mm cells (tests/unit/yettou_cases.hpp), the CI size of the check:
// a heavy-to-light transition nobody tuned (the added mass passes the body's at 16 ms), with no
// coupling key. Over the measured points to 8.59 ms the rms difference must be at most 0.10 m/s
// (the bound: the measurements' scatter and the 4 mm grid), the run must not be stopped
// by the guard, and the last outer residual must stay below 10 x outer_tolerance at every step.
#include "yettou_cases.hpp"

#include "solver/case.hpp"

using namespace plunge;

TEST(YettouDrop, FollowsTheMeasuredVelocityOn4mmCells) {
  const solver::Case c = solver::load_case(std::string(PLUNGE_SOURCE_DIR) + "/cases/yettou_drop_half.toml");
  const validation::YettouRun r = validation::run_yettou(c);  // throws DivergenceError if the guard stops it
  ASSERT_FALSE(std::isnan(r.contact));
  const validation::YettouErrors e = validation::compare_yettou(r, 8.6, "4 mm");
  validation::compare_yettou(r, 20, "4 mm, to 20 ms (not checked)");
  EXPECT_EQ(e.points, 5);
  EXPECT_LE(e.rms, 0.10);
  EXPECT_LT(r.worst_outer, 10.0);
}
