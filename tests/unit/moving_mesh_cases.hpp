// Still water seen from a moving grid: the case text and the run, shared by the default and the
// `long` moving-mesh tests.
#pragma once

#include "kernels/projection.hpp"
#include "solver/simulation.hpp"

#include <algorithm>
#include <sstream>
#include <string>

namespace plunge::validation {
// A 0.4 m square box, `cells` a side (1 cm cells by default), water up to z = 1.3 mm; `solver`
// adds lines to [solver]; adaptive steps up to dt_max.
inline std::string moving_still_water(const std::string& motion, const std::string& boundary, double end,
                                      int cells = 40, const std::string& solver = "", double dt_max = 2e-3) {
  std::ostringstream s;
  s << "[case]\nname = \"moving_still_water\"\n"
    << "[grid.x]\nlo = -0.2\nhi = 0.2\ncells = " << cells << "\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.01\ncells = 1\n"
    << "[grid.z]\nlo = -0.2\nhi = 0.2\ncells = " << cells << "\n"
    << "[water]\nlevel = 0.0013\n"
    << "[motion]\nmode = \"prescribed\"\n" << motion << "\n"
    << "[boundary]\n" << boundary << "\n"
    << "[time]\nend = " << end << "\ndt = " << std::min(1e-3, dt_max) << "\nadaptive = true\ndt_max = " << dt_max << "\n"
    << "[solver]\nmax_outer = 2\n" << solver << "\n";
  return s.str();
}

// The rotation case: pitching nose-up at 0.5 rad/s for 0.2 s about the origin on the free
// surface, inlets on the bottom and both sides, an outlet on top.
inline std::string pitching_still_water(int cells = 40, const std::string& solver = "", double dt_max = 2e-3) {
  return moving_still_water("pitch_rate = 0.5",
                            "x_lo = \"velocity_inlet\"\nx_hi = \"velocity_inlet\"\nz_lo = \"velocity_inlet\"\n"
                            "z_hi = \"pressure_outlet\"",
                            0.2, cells, solver, dt_max);
}

inline double max_velocity_over_run(const std::string& text, double* seconds = nullptr) {
  const solver::Case c = solver::parse_case(text, "moving_still_water");
  solver::Simulation sim(c);
  double worst = 0;
  std::ostringstream log;
  sim.run("", log, [&](const solver::Simulation& s, const solver::StepStats&) {
    for (int d = 0; d < 3; ++d) worst = std::max(worst, kernels::max_abs(s.grid().faces(d), s.fields().velocity[d]));
  });
  if (seconds) *seconds = sim.time();
  return worst;
}
}  // namespace plunge::validation
