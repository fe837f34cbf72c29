// Peak extraction (see peaks.hpp for the definitions).
#include "analysis/peaks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace plunge::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Vertex of the parabola through (t[k-1], f[k-1]), (t[k], f[k]), (t[k+1], f[k+1]) for a
// maximum at sample k; falls back to the sample at the ends or when the three are not concave.
void refine_maximum(const std::vector<double>& t, const std::vector<double>& f, std::size_t k,
                    double& t_peak, double& f_peak) {
  t_peak = t[k];
  f_peak = f[k];
  if (k == 0 || k + 1 >= t.size()) return;
  const double d1 = t[k - 1] - t[k];
  const double d2 = t[k + 1] - t[k];
  const double f1 = f[k - 1] - f[k];
  const double f2 = f[k + 1] - f[k];
  const double det = d1 * d2 * (d2 - d1);
  const double b = (f1 * d2 * d2 - f2 * d1 * d1) / det;
  const double c = (d1 * f2 - d2 * f1) / det;
  if (!(c < 0.0)) return;
  const double s = std::clamp(-b / (2.0 * c), d1, d2);
  t_peak = t[k] + s;
  f_peak = f[k] + b * s + c * s * s;
}

double value_at(const std::vector<double>& t, const std::vector<double>& v, double at) {
  return v.empty() ? nan : interpolate_at(t, v, at);
}

// Fills the state at t_peak (file clock) from the history.
void fill_state(const RunHistory& h, const Contact& c, double t_peak, PeakState& s) {
  s.t_peak = t_peak;
  s.t_star = t_peak - c.t;
  s.z_star = c.z - interpolate_at(h.t, h.z, t_peak);
  s.vz_star = -interpolate_at(h.t, h.vz, t_peak);
  s.kappa = s.vz_star / c.v_z0;
  s.theta = value_at(h.t, h.theta, t_peak);
  s.vx = value_at(h.t, h.vx, t_peak);
}

// The outermost instants at which f reaches `level` (interpolated between the samples around
// each crossing), the band's state there.
PeakBand peak_band_of(const RunHistory& h, const Contact& c, const std::vector<double>& t,
                      const std::vector<double>& f, double level) {
  std::size_t lo = 0, hi = f.size() - 1;
  while (lo < hi && f[lo] < level) ++lo;
  while (hi > lo && f[hi] < level) --hi;
  auto crossing = [&](std::size_t below, std::size_t above) {
    const double w = (level - f[below]) / (f[above] - f[below]);
    return t[below] + w * (t[above] - t[below]);
  };
  const double t_lo = lo > 0 ? crossing(lo - 1, lo) : t[lo];
  const double t_hi = hi + 1 < f.size() ? crossing(hi + 1, hi) : t[hi];
  // The state at each edge, as at the peak (kappa falls with time: the early edge is the high one).
  PeakState early, late;
  fill_state(h, c, t_lo, early);
  fill_state(h, c, t_hi, late);
  PeakBand b;
  b.t_star_lo = early.t_star;
  b.t_star_hi = late.t_star;
  b.kappa_hi = early.kappa;
  b.kappa_lo = late.kappa;
  return b;
}

}  // namespace

double interpolate_at(const std::vector<double>& t, const std::vector<double>& v, double at) {
  if (t.empty() || t.size() != v.size()) return nan;
  if (at <= t.front()) return v.front();
  if (at >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double w = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

Contact find_contact(const RunHistory& h, std::vector<std::string>* warnings) {
  Contact c;
  const std::size_t n = h.size();
  auto warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(h.source + ": " + w);
  };
  if (h.z_low.empty()) {
    // The file's own clock is taken to start at contact; a record that starts later than
    // t = 0 starts in the water.
    c.t = h.t[0] <= 0.0 && h.t[n - 1] >= 0.0 ? 0.0 : h.t[0];
    warn("no z_low column: t = " + std::to_string(c.t) + " s of the file is taken as the first water contact");
  } else if (h.z_low[0] <= 0.0) {
    warn("z_low <= 0 at the first sample: the body starts in the water, contact taken at t = " +
         std::to_string(h.t[0]) + " s");
    c.t = h.t[0];
    c.from_z_low = true;
  } else {
    std::size_t i = 1;
    while (i < n && h.z_low[i] > 0.0) ++i;
    if (i == n) {
      throw std::runtime_error(h.source + ": the body never touches the water (z_low > 0 in all " +
                               std::to_string(n) + " samples)");
    }
    const double w = h.z_low[i - 1] / (h.z_low[i - 1] - h.z_low[i]);
    c.t = h.t[i - 1] + w * (h.t[i] - h.t[i - 1]);
    c.from_z_low = true;
  }
  c.z = interpolate_at(h.t, h.z, c.t);
  c.v_z0 = -interpolate_at(h.t, h.vz, c.t);
  c.first_index = static_cast<std::size_t>(std::lower_bound(h.t.begin(), h.t.end(), c.t) - h.t.begin());
  if (!(c.v_z0 > 0.0)) {
    throw std::runtime_error(h.source + ": the body is not falling at first contact (t = " +
                             std::to_string(c.t) + " s, vz = " + std::to_string(-c.v_z0) +
                             " m/s); v_z0 must be downward");
  }
  return c;
}

double smoothed_maximum(const std::vector<double>& t, const std::vector<double>& f, const LowessOptions& smoothing) {
  const std::vector<double> fs = lowess(t, f, smoothing);
  const std::size_t k = static_cast<std::size_t>(std::max_element(fs.begin(), fs.end()) - fs.begin());
  double t_peak = 0.0, f_peak = 0.0;
  refine_maximum(t, fs, k, t_peak, f_peak);
  return f_peak;
}

PeakResult extract_peaks(const RunHistory& h, const PeakOptions& options) {
  PeakResult r;
  r.source = h.source;
  r.contact = find_contact(h, &r.warnings);
  const Contact& c = r.contact;
  const std::size_t i0 = c.first_index;
  const std::size_t n = h.size();
  if (n < i0 + 3) {
    throw std::runtime_error(h.source + ": " + std::to_string(n - i0) +
                             " samples after first contact; the peak search needs at least 3");
  }

  // Window from contact on.
  std::vector<double> tw(h.t.begin() + static_cast<std::ptrdiff_t>(i0), h.t.end());
  std::vector<double> azw(h.az.begin() + static_cast<std::ptrdiff_t>(i0), h.az.end());
  std::vector<double> axw;
  if (!h.ax.empty()) axw.assign(h.ax.begin() + static_cast<std::ptrdiff_t>(i0), h.ax.end());

  // Raw: the samples themselves.
  {
    const std::size_t k = static_cast<std::size_t>(std::max_element(azw.begin(), azw.end()) - azw.begin());
    r.raw.a_zmax = azw[k];
    fill_state(h, c, tw[k], r.raw);
    if (!axw.empty()) {
      std::size_t kx = 0;
      for (std::size_t i = 1; i < axw.size(); ++i) {
        if (std::abs(axw[i]) > std::abs(axw[kx])) kx = i;
      }
      r.raw.a_xmax = axw[kx];
      r.raw.t_axmax = tw[kx];
      r.raw.delay = tw[kx] - tw[k];
    } else {
      r.raw.a_xmax = r.raw.t_axmax = r.raw.delay = nan;
    }
  }

  // Smoothed: LOWESS, then the parabola vertex around the largest smoothed sample.
  {
    const std::vector<double> azs = lowess(tw, azw, options.smoothing);
    const std::size_t k = static_cast<std::size_t>(std::max_element(azs.begin(), azs.end()) - azs.begin());
    double t_peak = 0.0;
    refine_maximum(tw, azs, k, t_peak, r.smoothed.a_zmax);
    fill_state(h, c, t_peak, r.smoothed);
    r.band = peak_band_of(h, c, tw, azs, r.smoothed.a_zmax * (1.0 - peak_band));
    if (!axw.empty()) {
      std::vector<double> axs = lowess(tw, axw, options.smoothing);
      std::size_t kx = 0;
      for (std::size_t i = 1; i < axs.size(); ++i) {
        if (std::abs(axs[i]) > std::abs(axs[kx])) kx = i;
      }
      // Refine |ax| as a maximum of sign * ax.
      const double sign = axs[kx] < 0.0 ? -1.0 : 1.0;
      for (auto& v : axs) v *= sign;
      double tx = 0.0, ax_peak = 0.0;
      refine_maximum(tw, axs, kx, tx, ax_peak);
      r.smoothed.a_xmax = sign * ax_peak;
      r.smoothed.t_axmax = tx;
      r.smoothed.delay = tx - t_peak;
    } else {
      r.smoothed.a_xmax = r.smoothed.t_axmax = r.smoothed.delay = nan;
    }
    r.az_smoothed = azs;
  }

  r.t_from_contact.resize(tw.size());
  for (std::size_t i = 0; i < tw.size(); ++i) r.t_from_contact[i] = tw[i] - c.t;
  r.az = std::move(azw);
  return r;
}

}  // namespace plunge::analysis
