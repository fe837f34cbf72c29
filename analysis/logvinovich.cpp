// The modified Logvinovich model of wedge entry; the model and its checks are described in
// logvinovich.hpp.
#include "analysis/logvinovich.hpp"

#include "analysis/theory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace plunge::analysis {

namespace {

// With x = c sin(theta), the pressure as a function of theta in [0, pi/2) and the integral of
// p dx from 0 to theta in closed form (each term of p integrates exactly).
struct WedgeFlow {
  double tb, k, c, dc, h, hd, hdd;

  double pressure(double th) const {  // p / rho
    const double t = std::tan(th);
    return hdd * (c * std::cos(th) + c * tb * std::sin(th) - h) + hd * dc / std::cos(th) - 0.5 * hd * hd -
           0.5 * hd * hd * t * t / k;
  }
  // The part of the integral of (p / rho) dx that multiplies hdd: the added mass's share.
  double inertia_integral(double th) const {
    const double s = std::sin(th);
    return c * c * (0.5 * th + 0.25 * std::sin(2 * th)) + 0.5 * tb * c * c * s * s - h * c * s;
  }
  double integral(double th) const {
    const double s = std::sin(th);
    return hdd * inertia_integral(th) + hd * c * dc * th - 0.5 * hd * hd * c * s -
           0.5 * hd * hd * c * (std::log(1 / std::cos(th) + std::tan(th)) - s) / k;
  }
};

// Where p changes sign between a and b (p(a) and p(b) of opposite signs).
double sign_change(const WedgeFlow& f, double a, double b) {
  const bool positive_a = f.pressure(a) > 0;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    if ((f.pressure(m) > 0) == positive_a) a = m;
    else b = m;
  }
  return 0.5 * (a + b);
}

// The force on one side of the keel over rho and its derivative with respect to hdd: the
// integral from the keel to where p last falls below zero before the contact point (the model's
// p -> -infinity there; the water beyond is in the jet's root, not pressing on the body). A
// suction nearer the keel, which a strongly decelerating body feels, is kept: water holds the
// few tens of kPa below ambient involved. p is sampled on a grid fine enough to find its sign
// changes; the last one is then found by bisection. No sign change (p < 0 everywhere, at h = 0):
// no force.
void half_force(const WedgeFlow& f, double& force, double& dforce_dhdd) {
  constexpr int samples = 128;
  constexpr double th_max = 0.5 * pi * (1 - 1e-9);
  double a = 0, edge = 0;
  bool positive_a = f.pressure(0) > 0;
  for (int i = 1; i <= samples; ++i) {
    const double b = th_max * i / samples;
    const bool positive_b = f.pressure(b) > 0;
    if (positive_a && !positive_b) edge = sign_change(f, a, b);
    a = b;
    positive_a = positive_b;
  }
  force = f.integral(edge) - f.integral(0);
  dforce_dhdd = f.inertia_integral(edge) - f.inertia_integral(0);
}

WedgeFlow wedge_flow(double beta, double h, double hd, double hdd) {
  const double tb = std::tan(beta);
  return WedgeFlow{tb, 1 + tb * tb, wagner_pile_up * h / tb, wagner_pile_up * hd / tb, h, hd, hdd};
}

// hdd from M hdd + F(h, hd, hdd) = 0 by Newton's method: F is piecewise linear in hdd and
// non-decreasing (the bracket of hdd in p is positive on the wetted wedge), so the root is unique.
double deceleration_rate(double beta, double mass, double h, double hd, double rho) {
  double hdd = 0;
  for (int it = 0; it < 50; ++it) {
    double f = 0, df = 0;
    half_force(wedge_flow(beta, h, hd, hdd), f, df);
    const double residual = mass * hdd + 2 * rho * f, slope = mass + 2 * rho * df;
    const double next = hdd - residual / slope;
    if (std::abs(next - hdd) <= 1e-13 * (std::abs(next) + hd * hd / std::max(h, 1e-300))) return next;
    hdd = next;
  }
  return hdd;
}

}  // namespace

double logvinovich_wedge_force(double beta, double h, double hd, double hdd, double rho) {
  if (h <= 0) return 0;
  double f = 0, df = 0;
  half_force(wedge_flow(beta, h, hd, hdd), f, df);
  return 2 * rho * f;
}

double logvinovich_constant_speed_force_coefficient(double beta) {
  // F = C rho V^3 t: at V = 1, t = 1 (h = 1), rho = 1.
  return logvinovich_wedge_force(beta, 1.0, 1.0, 0.0, 1.0);
}

std::vector<LogvinovichSample> logvinovich_free_fall(double beta, double mass, double v0, double rho,
                                                     double h_end, int steps) {
  if (!(beta > 0 && beta < 0.5 * pi) || !(mass > 0) || !(v0 > 0) || !(rho > 0) || !(h_end > 0) || steps < 1)
    throw std::invalid_argument("logvinovich_free_fall: beta in (0, pi/2), mass, v0, rho, h_end > 0 and steps >= 1");
  // The step: the time to h_end at v0 would overshoot a body that slows down; take the time at
  // the momentum theory's speed with Wagner's pile-up, which decelerates more than the model, so
  // the samples reach h_end. t(h) = (h + K h^3 / (3 M)) / v0 (theory.hpp).
  const double tb = std::tan(beta);
  const double k = pi * rho * wagner_pile_up * wagner_pile_up / (2 * tb * tb);
  const double t_end = (h_end + k * h_end * h_end * h_end / (3 * mass)) / v0;
  const double dt = t_end / steps;
  std::vector<LogvinovichSample> out;
  double t = 0, h = 0, v = v0;
  const auto rate = [&](double hh, double vv) { return deceleration_rate(beta, mass, hh, vv, rho); };
  double a1 = rate(h, v);  // hdd at the sample just taken, the next step's first stage
  out.push_back({t, h, v, -a1});
  while (h < h_end) {
    const double a2 = rate(h + 0.5 * dt * v, v + 0.5 * dt * a1);
    const double a3 = rate(h + 0.5 * dt * (v + 0.5 * dt * a1), v + 0.5 * dt * a2);
    const double a4 = rate(h + dt * (v + 0.5 * dt * a2), v + dt * a3);
    h += dt * (v + dt * (a1 + a2 + a3) / 6);
    v += dt * (a1 + 2 * a2 + 2 * a3 + a4) / 6;
    t += dt;
    a1 = rate(h, v);
    out.push_back({t, h, v, -a1});
    if (out.size() > static_cast<size_t>(10 * steps)) break;  // v -> 0 before h_end
  }
  return out;
}

LogvinovichPeak logvinovich_peak(double beta, double mass, double v0, double rho) {
  const std::vector<LogvinovichSample> s =
      logvinovich_free_fall(beta, mass, v0, rho, 3 * penetration_at_peak(beta, 1.0, mass, rho));
  const auto peak = std::max_element(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.a < b.a; });
  if (peak + 1 == s.end()) throw std::runtime_error("logvinovich_peak: the deceleration still grows at the run's end");
  return {peak->a, peak->h, peak->v, peak->t};
}

double velocity_at_depth(const std::vector<LogvinovichSample>& samples, double h) {
  for (size_t n = 1; n < samples.size(); ++n)
    if (samples[n].h >= h) {
      const double w = (h - samples[n - 1].h) / (samples[n].h - samples[n - 1].h);
      return samples[n - 1].v + w * (samples[n].v - samples[n - 1].v);
    }
  return std::nan("");
}

}  // namespace plunge::analysis
