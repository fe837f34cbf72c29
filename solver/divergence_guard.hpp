// Stops a run at the first sign of divergence, with its cause (docs/bodies.md, section 5). Host
// only, no Kokkos: the Simulation feeds it one sample per step. Each rule is a symptom that, in
// the runs it was drawn from, came many steps before the run blew up (the Yettou drop without
// the fluid's added mass: the outer residual climbed from 1e-3 to 2 and the acceleration grew
// tenfold every 8 steps for 40 steps at dt_min before the Courant guard saw anything).
#pragma once

#include <string>

namespace plunge::solver {

struct GuardLimits {
  double outer_tolerance = 1e-3;     // [solver] outer_tolerance
  // The outer-residual rules watch the coupling: on with a free body. A flow without one is run
  // with few outer iterations by design (max_outer = 2 by default), and its residual sits above
  // the tolerance at a start without diverging (the coarse dam break: 0.022 at step 5, tolerance 1e-3).
  bool watch_outer_residual = true;
  bool adaptive = false;             // [time] adaptive: only then is dt at dt_min a symptom
  double dt_min = 1e-8;              // [time] dt_min [s]
  double max_acceleration = 9.81e4;  // [body] max_acceleration [m/s^2]; 0: no body
  double gravity = 9.81;             // growth below this acceleration is not counted [m/s^2]
};

struct GuardSample {
  long step = 0;
  double time = 0, dt = 0;
  double outer_residual = 0;       // the last outer iteration's
  bool pressure_converged = true;  // every pressure solve of the step reached its tolerance
  double acceleration = 0;         // the body's, |dv/dt| + |dw/dt| times its radius of gyration [m/s^2]
};

// The guard's streaks: part of a checkpoint, so that a restarted run stops where the
// uninterrupted one would.
struct GuardState {
  int high_residual = 0, unconverged_pressure = 0, growth = 0, at_dt_min = 0;
  double last_acceleration = 0;
};

class DivergenceGuard {
 public:
  static constexpr int residual_steps = 3;  // outer residual above 10 x outer_tolerance
  static constexpr int growth_steps = 3;    // acceleration up 3-fold or more per step
  static constexpr int dt_min_steps = 5;    // adaptive dt held at dt_min

  explicit DivergenceGuard(const GuardLimits& limits) : limits_(limits) {}

  // The cause when this step ends the run ("coupling: ...", "pressure solve: ...",
  // "Courant number: ..."), else an empty string.
  std::string check(const GuardSample& s);

  const GuardState& state() const { return state_; }
  void restore(const GuardState& s) { state_ = s; }

 private:
  GuardLimits limits_;
  GuardState state_;
};

}  // namespace plunge::solver
