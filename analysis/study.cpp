// Groups, theory beside the runs and the pile-up study (study.hpp).
#include "analysis/study.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace plunge::analysis {

RunTheory run_theory(const WedgeSetup& w, const PeakResult& peaks, const PeakState& used, const LowessOptions& smoothing,
                     double rho) {
  RunTheory r;
  const double v0 = peaks.contact.v_z0;
  r.beta_bar = average_deadrise(w.beta_left, w.beta_right);
  r.gamma_fit = paper_pile_up_fit(r.beta_bar);
  r.a_zmax = peak_acceleration_asymmetric(r.beta_bar, r.gamma_fit, w.mass, v0, rho);
  r.z_star = penetration_at_peak_asymmetric(r.beta_bar, r.gamma_fit, w.mass, rho);
  r.t_star = time_at_peak_asymmetric(r.beta_bar, r.gamma_fit, w.mass, v0, rho);
  r.gravity = momentum_theory_with_gravity(r.beta_bar, r.gamma_fit, w.mass, v0, w.gravity, rho);
  r.gamma_bar = average_pile_up_from_peak(used.a_zmax, v0, w.mass, r.beta_bar, rho);
  // The run's samples from contact on; the first may precede contact by a fraction of a step.
  std::vector<double> t;
  for (double s : peaks.t_from_contact) t.push_back(std::max(s, 0.0));
  if (t.size() >= 3) {
    const std::vector<double> a = momentum_theory_deceleration(r.beta_bar, r.gamma_fit, w.mass, v0, w.gravity, t, rho);
    r.lowess_bias = smoothed_maximum(t, a, smoothing) / r.gravity.a_zmax - 1.0;
  }
  return r;
}

std::vector<GroupSeries> group_series(const std::vector<std::string>& labels, const std::vector<RunPeak>& points,
                                      double rho) {
  std::vector<GroupSeries> groups;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    auto [it, added] = index.emplace(labels[i], groups.size());
    if (added) groups.push_back({labels[i], {}, false, {}});
    groups[it->second].runs.push_back(i);
  }
  for (GroupSeries& g : groups) {
    std::stable_sort(g.runs.begin(), g.runs.end(), [&](std::size_t a, std::size_t b) { return points[a].v0 < points[b].v0; });
    const double lo = points[g.runs.front()].v0, hi = points[g.runs.back()].v0;
    // Runs at one nominal speed differ in v_z0 by the interpolation of the contact only.
    if (g.runs.size() < 2 || !(hi - lo > 0.05 * std::abs(hi))) continue;
    std::vector<RunPeak> sub;
    for (std::size_t i : g.runs) sub.push_back(points[i]);
    g.fits = fit_series(sub, rho);
    g.fitted = true;
  }
  return groups;
}

PileUpStudy pile_up_study(const std::vector<std::optional<RunTheory>>& theory) {
  PileUpStudy s;
  for (std::size_t i = 0; i < theory.size(); ++i)
    if (theory[i]) s.runs.push_back(i);
  if (s.runs.size() < 2) return s;
  std::stable_sort(s.runs.begin(), s.runs.end(),
                   [&](std::size_t a, std::size_t b) { return theory[a]->beta_bar < theory[b]->beta_bar; });
  const double lo = theory[s.runs.front()]->beta_bar, hi = theory[s.runs.back()]->beta_bar;
  if (!(hi - lo > deg_to_rad(0.5))) return s;
  std::vector<double> beta_bar, gamma_bar;
  for (std::size_t i : s.runs) {
    beta_bar.push_back(theory[i]->beta_bar);
    gamma_bar.push_back(theory[i]->gamma_bar);
  }
  s.fit = fit_pile_up(beta_bar, gamma_bar);
  s.tan_lo = std::tan(lo);
  s.tan_hi = std::tan(hi);
  const auto paper = [](double x) { return paper_pile_up_fit_slope * x + paper_pile_up_fit_intercept; };
  s.largest_difference = std::max(std::abs(s.fit(s.tan_lo) - paper(s.tan_lo)), std::abs(s.fit(s.tan_hi) - paper(s.tan_hi)));
  s.present = true;
  return s;
}

}  // namespace plunge::analysis
