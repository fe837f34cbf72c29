// Peak extraction on synthetic histories whose peaks are known: the momentum-theory entry of
// a 30-degree wedge (tests/analysis/synthetic_history.hpp), whose a_z peak is eq (1) exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/peaks.hpp"
#include "analysis/theory.hpp"
#include "synthetic_history.hpp"

using namespace plunge::analysis;
using plunge::analysis::testing::SyntheticWedge;
using plunge::analysis::testing::make_history;

namespace {

struct Exact {
  double a, t, z, v;
};

Exact exact_peak(const SyntheticWedge& w) {
  const double b = deg_to_rad(w.beta_deg);
  return {peak_acceleration(b, w.gamma, w.mass, w.v0, w.rho), time_at_peak(b, w.gamma, w.mass, w.v0, w.rho),
          penetration_at_peak(b, w.gamma, w.mass, w.rho), velocity_at_peak(w.v0)};
}

}  // namespace

TEST(Peaks, ContactIsFirstZLowCrossing) {
  // z_low is quadratic in time before contact and the crossing lies between samples; linear
  // interpolation over one 1e-5 s step errs by at most g dt^2/8 in z_low, i.e. ~1e-11 s at
  // 5.5 m/s: 1e-9 s is tight and safe. v_z0 is -vz at contact, not at release (0.0123 s of
  // free fall earlier, 0.12 m/s slower): interpolating across the kink at contact errs by at
  // most g dt = 1e-4 m/s.
  SyntheticWedge w;
  const RunHistory h = make_history(w);
  const Contact c = find_contact(h);
  EXPECT_TRUE(c.from_z_low);
  EXPECT_NEAR(c.t, w.t_contact, 1e-9);
  EXPECT_NEAR(c.z, w.z_contact, 1e-8);
  EXPECT_NEAR(c.v_z0, w.v0, w.g * w.dt);
  EXPECT_GT(std::abs(-h.vz.front() - w.v0), 0.1) << "release velocity differs from v_z0";
  EXPECT_GE(h.t[c.first_index], c.t);
  EXPECT_LT(h.t[c.first_index - 1], c.t);
}

TEST(Peaks, RawPeakOfExactHistory) {
  // Noise-free: the raw peak is the largest sample, within one sample (dt = 1e-5 s, t* = 2.3e-3 s)
  // of the true one. a_zmax: at a flat maximum the sampling error is a'' dt^2/2 ~ 2e-5
  // relative: 1e-4. t*: within dt. z*, v*: within the change over dt (v dt, a dt).
  SyntheticWedge w;
  const PeakResult p = extract_peaks(make_history(w));
  const Exact e = exact_peak(w);
  EXPECT_NEAR(p.raw.a_zmax / e.a, 1.0, 1e-4);
  EXPECT_NEAR(p.raw.t_star, e.t, w.dt);
  EXPECT_NEAR(p.raw.z_star, e.z, w.v0 * w.dt);
  EXPECT_NEAR(p.raw.vz_star, e.v, e.a * w.dt);
  EXPECT_NEAR(p.raw.kappa, 5.0 / 6.0, e.a * w.dt / w.v0);
  // Pitch and surge velocity are linear in time: exact at the sample of the peak.
  EXPECT_NEAR(p.raw.theta, w.theta0 + w.theta_rate * p.raw.t_peak, 1e-10);
  EXPECT_NEAR(p.raw.vx, w.vx0 + w.vx_rate * p.raw.t_peak, 1e-10);
  EXPECT_NEAR(p.raw.t_peak - p.contact.t, p.raw.t_star, 1e-15);
}

TEST(Peaks, HorizontalPeakAndDelay) {
  // a_x is a Gaussian pulse of -80 m/s^2 at 4 ms after contact: the signed value of largest
  // magnitude is reported (negative here). Raw: within the sampling error a'' dt^2/2, i.e.
  // dt^2/(2 sigma^2) = 2e-5 relative (1e-4), delay within 2 dt. Smoothed: local linear LOWESS
  // flattens a peak by |f''| h^2 B/2 with B = (1/12)/(81/140) = 0.144 for tricube weights and
  // h = 60 samples (half of span 0.1 of 1200): 0.5 (0.6/1.5)^2 0.144 = 1.2% for the Gaussian,
  // so within 2% and below the true magnitude. The skewed a_z pulse (fast rise, slow decay)
  // has its smoothed peak moved later by ~1% of t*, 2.3e-5 s, the Gaussian's does not move:
  // delay within 5 dt.
  SyntheticWedge w;
  const PeakResult p = extract_peaks(make_history(w));
  const Exact e = exact_peak(w);
  EXPECT_LT(p.raw.a_xmax, 0.0);
  EXPECT_NEAR(p.raw.a_xmax / w.ax_peak, 1.0, 1e-4);
  EXPECT_NEAR(p.raw.delay, w.ax_time - e.t, 2.0 * w.dt);
  EXPECT_NEAR(p.smoothed.a_xmax / w.ax_peak, 1.0, 0.02);
  EXPECT_LT(std::abs(p.smoothed.a_xmax), std::abs(w.ax_peak));
  EXPECT_NEAR(p.smoothed.delay, w.ax_time - e.t, 5.0 * w.dt);
}

TEST(Peaks, SmoothedPeakOfNoisyHistory) {
  // Noise of 2% of a_zmax (12 m/s^2) on every sample. LOWESS (span 0.1 of the 1200 samples
  // after contact, 120 samples = 0.52 t*) averages it down to ~0.3% and flattens the peak by
  // |a''| h^2 B/2 ~ 0.7% (B = 0.144, see HorizontalPeakAndDelay): a_zmax within 2%, t* within
  // 5% (the peak is flat, so its time is less sharp than its value), z* within 5%, kappa within
  // 2% of 5/6 (it follows t* through dv/dt = -a: 5% of t* is 1.3% of v*). The raw maximum of
  // the noisy signal is biased up by about 2 sigma, 4%, which 2% does not admit.
  SyntheticWedge w;
  const Exact e = exact_peak(w);
  w.az_noise = 0.02 * e.a;
  const PeakResult p = extract_peaks(make_history(w));
  EXPECT_NEAR(p.smoothed.a_zmax / e.a, 1.0, 0.02);
  EXPECT_NEAR(p.smoothed.t_star / e.t, 1.0, 0.05);
  EXPECT_NEAR(p.smoothed.z_star / e.z, 1.0, 0.05);
  EXPECT_NEAR(p.smoothed.kappa / (5.0 / 6.0), 1.0, 0.02);
  EXPECT_GT(p.raw.a_zmax / e.a, 1.02) << "the raw peak of noise is biased, the smoothed one is not";
  // The smoothed state is interpolated at the refined time: pitch and v_x are linear in t.
  EXPECT_NEAR(p.smoothed.theta, w.theta0 + w.theta_rate * p.smoothed.t_peak, 1e-9);
  EXPECT_NEAR(p.smoothed.vx, w.vx0 + w.vx_rate * p.smoothed.t_peak, 1e-9);
  ASSERT_EQ(p.az_smoothed.size(), p.t_from_contact.size());
  // The first sample after contact, less the contact time (interpolated to ~1e-11 s, see
  // ContactIsFirstZLowCrossing).
  EXPECT_NEAR(p.t_from_contact.front(), w.dt - std::fmod(w.t_contact, w.dt), 1e-10);
}

TEST(Peaks, TheBandOfTheTheorysPulseIsItsOwnOnePercentBand) {
  // Noise-free momentum theory: a / a_max = (kappa / (5/6))^2.5 ((1 - kappa) / (1/6))^0.5 (see
  // PeakBand), which is 0.99 at kappa = 0.80138 and 0.86232 (bisection of that closed form). The
  // band is read from the LOWESS curve, which flattens the peak by ~0.4% (SmoothedPeakOfNoisyHistory,
  // HorizontalPeakAndDelay) and so widens it: a change of 0.1% in the curve moves an edge by
  // 0.1% / |d(a/a_max)/dkappa| = 0.001 / 0.65 = 0.0015, hence 0.006 on each edge.
  SyntheticWedge w;
  const PeakResult p = extract_peaks(make_history(w));
  EXPECT_NEAR(p.band.kappa_lo, 0.80138, 0.006);
  EXPECT_NEAR(p.band.kappa_hi, 0.86232, 0.006);
  EXPECT_LT(p.band.t_star_lo, p.smoothed.t_star);
  EXPECT_GT(p.band.t_star_hi, p.smoothed.t_star);
  EXPECT_LT(p.band.kappa_lo, p.smoothed.kappa);
  EXPECT_GT(p.band.kappa_hi, p.smoothed.kappa);
}

TEST(Peaks, WithoutZLowTheFileClockStartsAtContact) {
  // No z_low: t = 0 of the file is the contact. Shifting the synthetic clock so that contact
  // is at t = 0 must give the same peak as the z_low detection did (within one sample).
  SyntheticWedge w;
  w.t_start = -w.t_contact;
  w.t_end -= w.t_contact;
  w.t_contact = 0.0;
  w.with_z_low = false;
  const PeakResult p = extract_peaks(make_history(w));
  ASSERT_FALSE(p.warnings.empty());
  EXPECT_NE(p.warnings[0].find("z_low"), std::string::npos);
  EXPECT_DOUBLE_EQ(p.contact.t, 0.0);
  EXPECT_NEAR(p.contact.v_z0, w.v0, w.g * w.dt);
  EXPECT_NEAR(p.raw.t_star, exact_peak(w).t, w.dt);
}

TEST(Peaks, BadHistoriesAreErrors) {
  SyntheticWedge w;
  RunHistory h = make_history(w);
  RunHistory dry = h;
  for (auto& z : dry.z_low) z = std::abs(z) + 1.0;
  EXPECT_THROW(extract_peaks(dry), std::runtime_error);  // never touches the water
  RunHistory rising = h;
  for (auto& v : rising.vz) v = -v;
  EXPECT_THROW(extract_peaks(rising), std::runtime_error);  // moving up at contact
  try {
    extract_peaks(dry);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("never touches the water"), std::string::npos) << e.what();
  }
}
