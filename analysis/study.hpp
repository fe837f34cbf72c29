// A study over a set of runs (docs/analysis.md, "Studies"): the runs grouped by what was varied
// besides the speed, each group's fits against v0 (the paper's Figs 3-4, Table 2), the theory
// beside each wedge run, and, over runs of different average deadrise, the pile-up study of the
// paper's section 3.2.1 (Figs 12, 14, 15).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/fits.hpp"
#include "analysis/peaks.hpp"
#include "analysis/theory.hpp"

namespace plunge::analysis {

// What a run's case says of its body, for the theory beside it (`plunge analyze` reads it from
// RUN/case.toml). Angles in radians, beta_left = beta_right for a symmetric wedge. The mass is
// the whole wedge's per metre of span: a half wedge on a symmetry plane through its keel stands
// for a whole wedge of twice its mass.
struct WedgeSetup {
  double beta_left = 0.0, beta_right = 0.0;
  double mass = 0.0;      // kg/m
  double gravity = 9.81;  // m/s^2
  double water_level = 0.0;  // m, where the undisturbed free surface lies
  bool half = false;         // modelled on a symmetry plane through the keel (x >= 0)
};

struct RunSetup {
  std::string group;  // the values of the keys varied besides the speed ("" for a single group)
  std::optional<WedgeSetup> wedge;
};

// The theory beside one wedge run, with the paper's pile-up fit at its average deadrise
// (gamma = 1.266 at 20 deg, the value of Lu et al. that the paper uses for the 20-degree wedge).
struct RunTheory {
  double beta_bar = 0.0;   // eq (15) [rad]; the deadrise of a symmetric wedge
  double gamma_fit = 0.0;  // the paper's fit at beta_bar
  double a_zmax = 0.0, z_star = 0.0, t_star = 0.0;  // eq (17a, b, d) = eq (1a, b, d), no gravity
  GravityPeak gravity;     // momentum theory with gravity, same gamma
  double gamma_bar = 0.0;  // eq (16): the pile-up coefficient the run's own a_zmax gives
  // The smoothing's bias on the peak: LOWESS (with the run's options) of the gravity theory's
  // pulse sampled at the run's sample times, its peak against the pulse's own, relative.
  double lowess_bias = 0.0;
};

RunTheory run_theory(const WedgeSetup& wedge, const PeakResult& peaks, const PeakState& used, const LowessOptions& smoothing,
                     double rho);

// Runs of one group, fitted against v0 when their v0 spread (more than 5% of the largest).
struct GroupSeries {
  std::string label;
  std::vector<std::size_t> runs;  // indices into the runs, by ascending v0
  bool fitted = false;
  SeriesFits fits;
};

std::vector<GroupSeries> group_series(const std::vector<std::string>& labels, const std::vector<RunPeak>& points,
                                      double rho);

// gamma_bar against tan(beta_bar) over the wedge runs (Fig. 14b), present when their beta_bar
// spread (by more than 0.5 deg).
struct PileUpStudy {
  bool present = false;
  std::vector<std::size_t> runs;  // the wedge runs, by ascending beta_bar
  LinearFit fit;                  // gamma_bar = slope tan(beta_bar) + intercept
  double tan_lo = 0.0, tan_hi = 0.0;  // tan(beta_bar) over the runs
  // max |fit - paper's fit| over [tan_lo, tan_hi] (at an end: both are straight lines).
  double largest_difference = 0.0;
};

PileUpStudy pile_up_study(const std::vector<std::optional<RunTheory>>& theory);

}  // namespace plunge::analysis
