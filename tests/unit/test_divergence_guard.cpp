// The divergence guard (solver/divergence_guard.hpp): each rule on its own, the samples of an
// impact that must not stop a run, and a diverging coupling stopped at its first step with the
// cause named and the last good output kept.
#include "solver/divergence_guard.hpp"
#include "solver/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

using namespace plunge::solver;

namespace {

GuardSample sample(long step, double residual, double acceleration, double dt = 1e-5, bool pressure = true) {
  GuardSample s;
  s.step = step;
  s.time = step * dt;
  s.dt = dt;
  s.outer_residual = residual;
  s.acceleration = acceleration;
  s.pressure_converged = pressure;
  return s;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(DivergenceGuard, OuterResidualAboveTenTimesToleranceForThreeSteps) {
  GuardLimits limits;
  limits.outer_tolerance = 1e-3;
  DivergenceGuard g(limits);
  EXPECT_EQ(g.check(sample(1, 0.02, 10)), "");
  EXPECT_EQ(g.check(sample(2, 0.02, 10)), "");
  EXPECT_EQ(g.check(sample(3, 0.009, 10)), "");  // below 10 x tolerance: the count restarts
  EXPECT_EQ(g.check(sample(4, 0.02, 10)), "");
  EXPECT_EQ(g.check(sample(5, 0.02, 10)), "");
  const std::string why = g.check(sample(6, 0.02, 10));
  EXPECT_TRUE(contains(why, "coupling")) << why;
  EXPECT_TRUE(contains(why, "outer residual")) << why;
  // With the pressure solve failing too, the pressure solve is named.
  DivergenceGuard p(limits);
  for (long n = 1; n <= 2; ++n) EXPECT_EQ(p.check(sample(n, 0.02, 10, 1e-5, false)), "");
  EXPECT_TRUE(contains(p.check(sample(3, 0.02, 10, 1e-5, false)), "pressure solve"));
  // Without a free body the residual is not watched (a flow run with few outer iterations).
  limits.watch_outer_residual = false;
  DivergenceGuard flow(limits);
  for (long n = 1; n <= 6; ++n) EXPECT_EQ(flow.check(sample(n, 0.02, 0)), "");
}

TEST(DivergenceGuard, AccelerationGrowingThreefoldForThreeSteps) {
  DivergenceGuard g{GuardLimits{}};
  EXPECT_EQ(g.check(sample(1, 1e-4, 20)), "");
  EXPECT_EQ(g.check(sample(2, 1e-4, 60)), "");   // 3x: 1
  EXPECT_EQ(g.check(sample(3, 1e-4, 180)), "");  // 2
  const std::string why = g.check(sample(4, 1e-4, 540));  // 3
  EXPECT_TRUE(contains(why, "coupling")) << why;
  EXPECT_TRUE(contains(why, "grew 3-fold")) << why;
  // Below gravity nothing counts: a body starting from rest at 1e-3, 3e-3, ... is not diverging.
  DivergenceGuard quiet{GuardLimits{}};
  double a = 1e-3;
  for (long n = 1; n <= 6; ++n, a *= 3) EXPECT_EQ(quiet.check(sample(n, 1e-4, a)), "");
}

TEST(DivergenceGuard, ImpactRiseDoesNotStopTheRun) {
  // The 20-degree wedge's free fall: 9.81 m/s^2 before contact, then about 1000 m/s^2 within
  // some 70 steps (1.07 per step on average, at most 2.4 in one step at contact), residuals
  // below 10 x tolerance.
  DivergenceGuard g{GuardLimits{}};
  long n = 1;
  for (; n <= 10; ++n) EXPECT_EQ(g.check(sample(n, 1e-4, 9.81)), "");
  EXPECT_EQ(g.check(sample(n++, 5e-3, 23.5)), "");
  double a = 23.5;
  for (; n <= 90; ++n, a = std::min(a * 1.07, 1000.0)) EXPECT_EQ(g.check(sample(n, 5e-3, a)), "") << n;
}

TEST(DivergenceGuard, AdaptiveStepHeldAtDtMinForFiveSteps) {
  GuardLimits limits;
  limits.adaptive = true;
  limits.dt_min = 1e-8;
  DivergenceGuard g(limits);
  for (long n = 1; n <= 4; ++n) EXPECT_EQ(g.check(sample(n, 1e-4, 10, 1e-8)), "");
  const std::string why = g.check(sample(5, 1e-4, 10, 1e-8));
  EXPECT_TRUE(contains(why, "Courant number")) << why;
  limits.adaptive = false;  // a fixed step equal to dt_min is the user's choice
  DivergenceGuard fixed(limits);
  for (long n = 1; n <= 8; ++n) EXPECT_EQ(fixed.check(sample(n, 1e-4, 10, 1e-8)), "");
}

TEST(DivergenceGuard, AccelerationAboveMaxAcceleration) {
  GuardLimits limits;
  limits.max_acceleration = 1e4 * 9.81;
  DivergenceGuard g(limits);
  EXPECT_EQ(g.check(sample(1, 1e-4, 9e4)), "");
  EXPECT_TRUE(contains(g.check(sample(2, 1e-4, 1e5)), "max_acceleration"));
}

TEST(DivergenceGuard, LightBodyWithAWrongAddedMassStopsAtItsFirstStep) {
  // A cylinder of a hundredth of the water's density, with the computed added mass overridden by
  // a negligible one: the outer loop multiplies the acceleration's error by about -100 per
  // iteration, and the first step ends with a runaway body and fields. The run must stop there,
  // name the coupling (not the Courant number it leads to), write nothing of that step, and
  // leave the history and the fields of the last good step (the initial state) readable.
  const double radius = 0.1;
  std::ostringstream t;
  t << "[case]\nname = \"light_cylinder\"\n"
    << "[grid.x]\nlo = -1.0\nhi = 1.0\ncells = 80\n[grid.y]\nlo = 0.0\nhi = 0.025\ncells = 1\n"
    << "[grid.z]\nlo = -1.6\nhi = 0.4\ncells = 80\n[water]\nlevel = 0.0\n"
    << "[body]\ntype = \"cylinder\"\nradius = " << radius << "\nmass = 0.3136\nposition = [0.0, 0.0, -0.8]\n"
    << "added_mass = [0.0, 0.0, 1e-6, 0.0, 0.0, 0.0]\n"
    << "[motion]\nmode = \"free\"\nfree_dofs = [\"heave\"]\n"
    << "[time]\nend = 0.01\ndt = 0.001\n[solver]\nmax_outer = 10\n";
  const Case c = parse_case(t.str(), "light_cylinder");
  const std::string dir = (std::filesystem::temp_directory_path() / "plunge_guard_test").string();
  std::filesystem::remove_all(dir);
  Simulation sim(c);
  std::ostringstream log;
  try {
    sim.run(dir, log);
    FAIL() << "the run went through:\n" << log.str();
  } catch (const DivergenceError& e) {
    const std::string why = e.what();
    std::printf("[ guard ] %s\n", why.c_str());
    EXPECT_TRUE(contains(why, "diverged at step 1,")) << why;
    EXPECT_TRUE(contains(why, ": coupling: ")) << why;
    EXPECT_TRUE(contains(why, "max_acceleration")) << why;
  }
  EXPECT_EQ(sim.step(), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/history.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/fields/snap_000000.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/fields/snap_000001.h5"));
  std::filesystem::remove_all(dir);
}

namespace {

// A water column of 0.1 m collapsing in a closed 0.4 x 0.2 m box, 32 x 16 cells, with the speed
// limits of the Mach-number guard lowered so that the first tenths of a second pass them.
Case collapsing_column(double max_air_speed, double max_water_speed) {
  std::ostringstream t;
  t << "[case]\nname = \"collapsing_column\"\n"
    << "[grid.x]\nlo = 0.0\nhi = 0.4\ncells = 32\n[grid.y]\nlo = 0.0\nhi = 0.0125\ncells = 1\n"
    << "[grid.z]\nlo = 0.0\nhi = 0.2\ncells = 16\n"
    << "[[water.boxes]]\nx = [0.0, 0.1]\nz = [0.0, 0.1]\n"
    << "[time]\nend = 0.3\ndt = 0.002\n"
    << "[solver]\nmax_air_speed = " << max_air_speed << "\nmax_water_speed = " << max_water_speed << "\n";
  return parse_case(t.str(), "collapsing_column");
}

// The run's stop message, or an empty string when it went through.
std::string stop_message(const Case& c, const std::string& dir, long* steps) {
  std::filesystem::remove_all(dir);
  Simulation sim(c);
  std::ostringstream log;
  std::string why;
  try {
    sim.run(dir, log);
  } catch (const DivergenceError& e) {
    why = e.what();
  }
  *steps = sim.step();
  return why;
}

}  // namespace

TEST(DivergenceGuard, SpeedAboveTheFluidsLimitStopsTheRunWhereItHappens) {
  // The front of a collapsing column reaches about sqrt(2 g h) = 1.4 m/s: with max_water_speed
  // = 0.5 m/s the run stops once the water passes it, names the fluid and the limit, and keeps
  // the fields of that (finite) step. The air it pushes aside is watched by its own limit.
  const std::string dir = (std::filesystem::temp_directory_path() / "plunge_speed_guard").string();
  long steps = 0;
  std::string why = stop_message(collapsing_column(0, 0.5), dir, &steps);
  std::printf("[ guard ] %s\n", why.c_str());
  EXPECT_TRUE(contains(why, "run stopped at step " + std::to_string(steps) + ",")) << why;
  EXPECT_TRUE(contains(why, "Mach number: the water moves at ")) << why;
  EXPECT_TRUE(contains(why, "max_water_speed = 0.5 m/s")) << why;
  EXPECT_GT(steps, 3);
  EXPECT_TRUE(std::filesystem::exists(dir + "/history.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.h5"));
  char snap[32];
  std::snprintf(snap, sizeof snap, "/fields/snap_%06ld.h5", steps);
  EXPECT_TRUE(std::filesystem::exists(dir + snap)) << snap;

  why = stop_message(collapsing_column(0.05, 0), dir, &steps);
  std::printf("[ guard ] %s\n", why.c_str());
  EXPECT_TRUE(contains(why, "Mach number: the air moves at ")) << why;
  EXPECT_TRUE(contains(why, "max_air_speed = 0.05 m/s")) << why;

  // Both limits off (0): the run goes to its end.
  Case c = collapsing_column(0, 0);
  c.time.end = 0.02;
  why = stop_message(c, dir, &steps);
  EXPECT_TRUE(why.empty()) << why;
  EXPECT_EQ(steps, 10);
  std::filesystem::remove_all(dir);
}
