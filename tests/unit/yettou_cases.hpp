// The free fall of the 25-degree wedge of Yettou, Desrochers and Champoux (2006) (Fluid Dyn. Res.
// 38, "Experimental study on the water impact of a symmetrical wedge"), cases/yettou_drop_half.toml:
// the run and its comparison with the measured velocity (tests/long/test_coupling_long.cpp).
#pragma once

#include "solver/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace plunge::validation {

// The measured velocity, digitised (t in ms after the keel crosses the undisturbed level, v in m/s).
struct YettouPoint {
  double t_ms, v;
};
inline const std::vector<YettouPoint>& yettou_measurements() {
  static const std::vector<YettouPoint> points{{0.30, 5.054}, {3.03, 4.965},  {5.05, 4.814},  {6.76, 4.635},
                                               {8.59, 4.341}, {11.77, 3.744}, {16.13, 2.968}, {22.35, 2.407},
                                               {30.48, 2.069}, {39.93, 1.777}};
  return points;
}

struct YettouRun {
  std::vector<double> t, keel, v;  // per step: time [s], keel height above the level [m], -v_z [m/s]
  double worst_outer = 0;          // largest last-outer residual / outer_tolerance over the steps
  double contact = std::nan("");   // interpolated time of the keel's crossing [s]
  double v_contact = std::nan("");  // -v_z then [m/s]: the measured drop's 5.05 m/s
  long steps = 0;
  double wall_seconds = 0;
};

inline YettouRun run_yettou(const solver::Case& c) {
  solver::Simulation sim(c);
  YettouRun r;
  r.t.push_back(0);
  r.keel.push_back(c.body.position[2]);
  r.v.push_back(-c.motion.velocity[2]);
  std::ostringstream log;
  const auto t0 = std::chrono::steady_clock::now();
  sim.run("", log, [&](const solver::Simulation& s, const solver::StepStats& st) {
    r.t.push_back(s.time());
    r.keel.push_back(s.body()->lowest_point_height());
    r.v.push_back(-s.body()->rigid_body().state().velocity.z());
    r.worst_outer = std::max(r.worst_outer, st.outer_residual / c.solver.outer_tolerance);
  });
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = sim.step();
  for (size_t n = 1; n < r.t.size(); ++n)
    if (r.keel[n - 1] > 0 && r.keel[n] <= 0) {
      const double f = r.keel[n - 1] / (r.keel[n - 1] - r.keel[n]);
      r.contact = r.t[n - 1] + (r.t[n] - r.t[n - 1]) * f;
      r.v_contact = r.v[n - 1] + (r.v[n] - r.v[n - 1]) * f;
      break;
    }
  return r;
}

// The run's velocity at t_ms after contact, linear between steps (NaN past the run's end).
inline double velocity_at(const YettouRun& r, double t_ms) {
  const double t = r.contact + 1e-3 * t_ms;
  for (size_t n = 1; n < r.t.size(); ++n)
    if (r.t[n] >= t) return r.v[n - 1] + (r.v[n] - r.v[n - 1]) * (t - r.t[n - 1]) / (r.t[n] - r.t[n - 1]);
  return std::nan("");
}

struct YettouErrors {
  double rms = 0, worst = 0;
  int points = 0;
};

// Every measured point up to t_max_ms, printed with the run's value.
inline YettouErrors compare_yettou(const YettouRun& r, double t_max_ms, const std::string& label) {
  YettouErrors e;
  std::printf("[ yettou ] %s: contact at %.3f ms at %.4f m/s, %ld steps, %.0f s wall, largest outer residual %.2f x "
              "tolerance\n",
              label.c_str(), r.contact * 1e3, r.v_contact, r.steps, r.wall_seconds, r.worst_outer);
  for (const YettouPoint& p : yettou_measurements()) {
    if (p.t_ms > t_max_ms) break;
    const double v = velocity_at(r, p.t_ms);
    std::printf("[ yettou ]   t %6.2f ms: measured %.3f m/s, plunge %.3f m/s, difference %+.3f\n", p.t_ms, p.v, v,
                v - p.v);
    e.rms += (v - p.v) * (v - p.v);
    e.worst = std::max(e.worst, std::abs(v - p.v));
    ++e.points;
  }
  e.rms = std::sqrt(e.rms / std::max(e.points, 1));
  std::printf("[ yettou ] %s: rms %.3f m/s, largest %.3f m/s over %d points\n", label.c_str(), e.rms, e.worst, e.points);
  return e;
}

}  // namespace plunge::validation
