// Peak extraction from a body history: the quantities of the paper's Figs 3-4, 15-18.
//
// Contact: t = 0 and z = 0 of the analysis are the first water contact of the lowest body
// point, the first time z_low crosses 0 from above (linear interpolation between the two
// samples around the crossing). Without a z_low column, t = 0 of the file is the contact (the
// first sample if the record starts after t = 0); when z_low <= 0 already at the first sample,
// the first sample is. A warning says so in both cases. v_z0 is the
// downward velocity at that instant, -vz interpolated at contact (positive when falling), not
// the velocity at release: gravity has changed it by g t_fall in between.
//
// Peaks, searched over the samples at or after contact:
//   a_zmax   largest az (upward deceleration positive); t* = t(a_zmax) - t_contact;
//   z*       penetration from contact, z_contact - z(t*);
//   v_z*     downward velocity -vz at t*; kappa = v_z*/v_z0 (theory 5/6, eq 1c);
//   theta*, v_x*  pitch and horizontal velocity at t*;
//   a_xmax   ax of largest magnitude, reported with its sign (the surge load can be either a
//            drag, negative for a body moving in +x, or a push), and its time;
//   delay    t(a_xmax) - t(a_zmax).
// Raw: the largest sample itself, state taken at that sample. Smoothed: LOWESS of az (and ax)
// over the samples from contact on (the span is a fraction of those samples, so it does not
// depend on how long the free fall before contact was recorded); the largest smoothed sample
// is refined by the vertex of the parabola through it and its two neighbours (the smoothed
// curve is smooth, so that removes the sampling error), and the state is interpolated
// linearly at the refined time.
#pragma once

#include <string>
#include <vector>

#include "analysis/history.hpp"
#include "analysis/lowess.hpp"

namespace plunge::analysis {

struct Contact {
  double t = 0.0;        // time of first contact in the file's clock [s]
  double z = 0.0;        // z of the reference point at contact [m]
  double v_z0 = 0.0;     // downward velocity at contact [m/s], > 0 when falling
  bool from_z_low = false;
  std::size_t first_index = 0;  // first sample with t >= contact time
};

// Everything extracted at one peak; NaN where the column it needs is absent.
struct PeakState {
  double a_zmax = 0.0;   // [m/s^2]
  double t_peak = 0.0;   // file clock [s]
  double t_star = 0.0;   // from contact [s]
  double z_star = 0.0;   // penetration from contact [m]
  double vz_star = 0.0;  // downward velocity at the peak [m/s]
  double kappa = 0.0;    // vz_star/v_z0
  double theta = 0.0;    // pitch at the peak [deg]
  double vx = 0.0;       // horizontal velocity at the peak [m/s]
  double a_xmax = 0.0;   // signed ax of largest magnitude [m/s^2]
  double t_axmax = 0.0;  // file clock [s]
  double delay = 0.0;    // t(a_xmax) - t(a_zmax) [s]
};

struct PeakOptions {
  // The paper's span is 0.03 to 0.2 (section 3.1); 0.1 by default. No robustness iterations by
  // default: their bisquare weights are scaled by the median residual, and on a clean signal
  // that residual is the smoothing bias itself, so they discard the samples around the peak
  // (on a noise-free momentum-theory pulse, span 0.2, one iteration overshoots a_zmax by 30%).
  // Ask for them (e.g. 3, R's default) when isolated pressure spikes pull the plain smooth.
  // delta = 0 fits at every sample: the histories are short enough.
  LowessOptions smoothing{0.1, 0, 0.0};
};

// How well the smoothed peak's instant is defined: the first and last times at which the LOWESS
// curve of az is within `peak_band` (1%) of its maximum, and the state there. Momentum theory's
// pulse is flat at its top: with a = 2 C z v0^2 kappa^3 / M and C z^2 = M (1/kappa - 1) (eq 1),
// a is proportional to kappa^2.5 (1 - kappa)^0.5, so a / a_max = 1 - 10.8 (kappa - 5/6)^2 near the
// peak: the 1% band holds kappa in 5/6 +- 0.030, and a ripple of 0.45% left in the smooth can move
// the maximum's kappa (and t*, z*) by 0.02. The band says how far it can move on this signal.
struct PeakBand {
  double t_star_lo = 0.0, t_star_hi = 0.0;  // from contact [s]
  double kappa_lo = 0.0, kappa_hi = 0.0;    // kappa at t_star_hi and at t_star_lo
};
constexpr double peak_band = 0.01;

struct PeakResult {
  std::string source;
  Contact contact;
  PeakState raw;
  PeakState smoothed;
  PeakBand band;  // of the smoothed peak
  // The samples from contact on, with the time shifted to contact, and their smooths (for plots).
  std::vector<double> t_from_contact, az, az_smoothed;
  std::vector<std::string> warnings;
};

Contact find_contact(const RunHistory& h, std::vector<std::string>* warnings = nullptr);
PeakResult extract_peaks(const RunHistory& h, const PeakOptions& options = {});

// The largest value of LOWESS(t, f), refined by the parabola through it and its neighbours, as
// extract_peaks reads a smoothed peak.
double smoothed_maximum(const std::vector<double>& t, const std::vector<double>& f, const LowessOptions& smoothing);

// Linear interpolation of column v at time t (t inside [t.front(), t.back()]).
double interpolate_at(const std::vector<double>& t, const std::vector<double>& v, double at);

}  // namespace plunge::analysis
