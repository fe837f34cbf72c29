// Least-squares fits and their comparison with the momentum theory (see fits.hpp).
#include "analysis/fits.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace plunge::analysis {

LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y, const std::string& what) {
  if (x.size() != y.size()) {
    throw std::runtime_error(what + ": " + std::to_string(x.size()) + " x values but " +
                             std::to_string(y.size()) + " y values");
  }
  const std::size_t n = x.size();
  if (n < 2) {
    throw std::runtime_error(what + ": " + std::to_string(n) +
                             " point(s); a straight-line fit needs at least 2");
  }
  bool distinct = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::runtime_error(what + ": point " + std::to_string(i) + " is not finite");
    }
    if (x[i] != x[0]) distinct = true;
  }
  if (!distinct) throw std::runtime_error(what + ": all x are equal, no slope can be fitted");

  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 2);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = 1.0;
    a(r, 1) = x[i];
    b(r) = y[i];
  }
  const Eigen::Vector2d coef = a.colPivHouseholderQr().solve(b);

  LinearFit fit;
  fit.n = n;
  fit.intercept = coef(0);
  fit.slope = coef(1);
  double y_mean = 0.0;
  for (double v : y) y_mean += v;
  y_mean /= static_cast<double>(n);
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = y[i] - fit(x[i]);
    ss_res += e * e;
    ss_tot += (y[i] - y_mean) * (y[i] - y_mean);
  }
  fit.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::numeric_limits<double>::quiet_NaN();
  fit.rmse = std::sqrt(ss_res / static_cast<double>(n));
  return fit;
}

double rmse(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) {
    throw std::runtime_error("rmse: the two series have " + std::to_string(a.size()) + " and " +
                             std::to_string(b.size()) + " values");
  }
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

LinearFit fit_pile_up(const std::vector<double>& beta_bar, const std::vector<double>& gamma_bar) {
  std::vector<double> t(beta_bar.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = std::tan(beta_bar[i]);
  return fit_linear(t, gamma_bar, "gamma_bar vs tan(beta_bar)");
}

SeriesFits fit_series(const std::vector<RunPeak>& runs, double rho) {
  if (runs.size() < 2) {
    throw std::runtime_error(std::to_string(runs.size()) +
                             " run(s) given; the fits over v0 need at least 2 runs with different v_z0");
  }
  const std::size_t n = runs.size();
  std::vector<double> v0(n), v0sq(n), inv_v0(n), az(n), ts(n), zs(n), vs(n), kap(n), ax(n);
  bool has_ax = true;
  for (std::size_t i = 0; i < n; ++i) {
    const RunPeak& r = runs[i];
    v0[i] = r.v0;
    v0sq[i] = r.v0 * r.v0;
    inv_v0[i] = 1.0 / r.v0;
    az[i] = r.a_zmax;
    ts[i] = r.t_star;
    zs[i] = r.z_star;
    vs[i] = r.vz_star;
    kap[i] = r.kappa;
    ax[i] = r.a_xmax;
    if (!std::isfinite(r.a_xmax)) has_ax = false;
  }
  // A heave-only body has ax = 0 throughout: nothing to fit.
  if (std::all_of(ax.begin(), ax.end(), [](double a) { return a == 0.0; })) has_ax = false;
  SeriesFits f;
  f.rho = rho;
  f.az_vs_v0sq = fit_linear(v0sq, az, "a_zmax vs v0^2");
  f.tstar_vs_inv_v0 = fit_linear(inv_v0, ts, "t* vs 1/v0");
  f.vzstar_vs_v0 = fit_linear(v0, vs, "v_z* vs v0");
  f.has_axmax = has_ax;
  if (has_ax) f.axmax_vs_v0 = fit_linear(v0, ax, "a_xmax vs v0");
  if (!(f.az_vs_v0sq.slope > 0.0)) {
    throw std::runtime_error("a_zmax vs v0^2: slope " + std::to_string(f.az_vs_v0sq.slope) +
                             " is not positive, so no shape factor follows from eq (2)");
  }
  f.shape_factor_s = shape_factor_eq2_from_slope(f.az_vs_v0sq.slope, rho);
  f.shape_factor_st = shape_factor_table2_from_slope(f.az_vs_v0sq.slope, rho);
  f.z_star_theory = penetration_at_peak_table2(f.shape_factor_st, rho);
  f.t_star_theory.resize(n);
  f.vz_star_theory.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.t_star_theory[i] = time_at_peak_table2(f.shape_factor_st, v0[i], rho);
    f.vz_star_theory[i] = velocity_at_peak(v0[i]);
  }
  f.rmse_z_star = rmse(zs, std::vector<double>(n, f.z_star_theory));
  f.rmse_t_star = rmse(ts, f.t_star_theory);
  f.rmse_vz_star = rmse(vs, f.vz_star_theory);
  f.rmse_kappa = rmse(kap, std::vector<double>(n, velocity_ratio_at_peak));
  return f;
}

}  // namespace plunge::analysis
