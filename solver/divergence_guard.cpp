#include "solver/divergence_guard.hpp"

#include <cmath>
#include <sstream>

namespace plunge::solver {

std::string DivergenceGuard::check(const GuardSample& s) {
  std::ostringstream why;
  state_.high_residual = limits_.watch_outer_residual && s.outer_residual > 10 * limits_.outer_tolerance ? state_.high_residual + 1 : 0;
  state_.unconverged_pressure = s.pressure_converged ? 0 : state_.unconverged_pressure + 1;
  const bool grows = state_.last_acceleration > 0 && s.acceleration > limits_.gravity && s.acceleration >= 3 * state_.last_acceleration;
  state_.growth = grows ? state_.growth + 1 : 0;
  state_.last_acceleration = s.acceleration;
  state_.at_dt_min = limits_.adaptive && s.dt <= limits_.dt_min * (1 + 1e-12) ? state_.at_dt_min + 1 : 0;

  if (limits_.max_acceleration > 0 && s.acceleration > limits_.max_acceleration) {
    why << "coupling: the body's acceleration " << s.acceleration << " m/s^2 exceeds [body] max_acceleration = "
        << limits_.max_acceleration << " m/s^2";
  } else if (state_.growth >= growth_steps) {
    why << "coupling: the body's acceleration grew 3-fold or more in each of the last " << growth_steps
        << " steps (now " << s.acceleration << " m/s^2)";
  } else if (state_.high_residual >= residual_steps && state_.unconverged_pressure >= residual_steps) {
    why << "pressure solve: it stopped short of pressure_tolerance, and the outer residual stayed above 10 x "
        << "outer_tolerance, in each of the last " << residual_steps << " steps (now " << s.outer_residual
        << "; raise pressure_max_iterations or check the pressure boundaries)";
  } else if (state_.high_residual >= residual_steps) {
    why << "coupling: the SIMPLE outer residual stayed above 10 x outer_tolerance = " << 10 * limits_.outer_tolerance
        << " in each of the last " << residual_steps << " steps (now " << s.outer_residual
        << "; raise max_outer or lower dt)";
  } else if (state_.at_dt_min >= dt_min_steps) {
    why << "Courant number: the adaptive step has been held at dt_min = " << limits_.dt_min << " s for "
        << dt_min_steps << " steps";
  }
  return why.str();
}

}  // namespace plunge::solver
