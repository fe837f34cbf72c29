// Momentum theory of wedge entry: eqs (1)-(4), (15)-(17) of the paper. The derivation is in
// theory.hpp.
#include "analysis/theory.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace plunge::analysis {

namespace {

constexpr double five_sixths_cubed = (5.0 / 6.0) * (5.0 / 6.0) * (5.0 / 6.0);

// (5/6)^3 sqrt(2 pi rho/5): the factor between v0^2/sqrt(S_T) (or S v0^2) and a_zmax, eq (2).
double acceleration_factor(double rho) { return five_sixths_cubed * std::sqrt(2.0 * pi * rho / 5.0); }

std::string format_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

void require_positive(double v, const char* name, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::runtime_error(std::string(name) + " = " + format_number(v, 6) + " " + unit +
                             " is not a positive number");
  }
}

void require_deadrise(double deg, const char* name) {
  if (!(deg > 0.0 && deg < 90.0)) {
    throw std::runtime_error(std::string(name) + " = " + format_number(deg, 6) +
                             " deg is outside (0, 90)");
  }
}

}  // namespace

double deg_to_rad(double deg) { return deg * pi / 180.0; }
double rad_to_deg(double rad) { return rad * 180.0 / pi; }

double peak_acceleration(double beta, double gamma, double mass, double v0, double rho) {
  // eq (1a)
  return v0 * v0 * five_sixths_cubed * gamma / std::tan(beta) * std::sqrt(2.0 * pi * rho / (5.0 * mass));
}

double penetration_at_peak(double beta, double gamma, double mass, double rho) {
  // eq (1b), tan(beta) outside the root as in (17b): h* = sqrt(M/(5K)).
  return std::sqrt(2.0 * mass / (5.0 * pi * rho * gamma * gamma)) * std::tan(beta);
}

double velocity_at_peak(double v0) { return velocity_ratio_at_peak * v0; }  // eq (1c)

double time_at_peak(double beta, double gamma, double mass, double v0, double rho) {
  // eq (1d): t* = (16/15) h*/v0.
  return 16.0 / 15.0 * penetration_at_peak(beta, gamma, mass, rho) / v0;
}

double shape_factor_eq2(double beta, double gamma, double mass) {
  return gamma / (std::sqrt(mass) * std::tan(beta));
}

double peak_acceleration_eq2(double s, double v0, double rho) {
  return acceleration_factor(rho) * s * v0 * v0;  // eq (2)
}

double penetration_at_peak_eq3(double s, double rho) {
  return std::sqrt(2.0 / (5.0 * pi * rho)) / s;  // eq (3)
}

double time_at_peak_eq4(double s, double v0, double rho) {
  return 16.0 / 15.0 * penetration_at_peak_eq3(s, rho) / v0;  // eq (4)
}

double shape_factor_eq2_from_slope(double k, double rho) { return k / acceleration_factor(rho); }

double shape_factor_table2(double beta, double gamma, double mass) {
  const double t = std::tan(beta);
  return mass * t * t / (gamma * gamma);
}

double shape_factor_table2_from_eq2(double s) { return 1.0 / (s * s); }

double peak_acceleration_table2(double s_t, double v0, double rho) {
  return acceleration_factor(rho) * v0 * v0 / std::sqrt(s_t);
}

double penetration_at_peak_table2(double s_t, double rho) {
  return std::sqrt(2.0 * s_t / (5.0 * pi * rho));
}

double time_at_peak_table2(double s_t, double v0, double rho) {
  return 16.0 / 15.0 * penetration_at_peak_table2(s_t, rho) / v0;
}

double shape_factor_table2_from_slope(double k, double rho) {
  const double r = acceleration_factor(rho) / k;
  return r * r;
}

double average_deadrise(double beta_left, double beta_right) {
  // eq (15): the harmonic mean of the two tangents.
  const double tl = std::tan(beta_left);
  const double tr = std::tan(beta_right);
  return std::atan(2.0 * tl * tr / (tl + tr));
}

double average_pile_up_from_peak(double a_zmax, double v0, double mass, double beta_bar, double rho) {
  // eq (16)
  return a_zmax / (v0 * v0 * five_sixths_cubed * std::sqrt(2.0 * pi * rho / (5.0 * mass))) *
         std::tan(beta_bar);
}

double paper_pile_up_fit(double beta_bar) {
  return paper_pile_up_fit_slope * std::tan(beta_bar) + paper_pile_up_fit_intercept;
}

bool paper_pile_up_fit_in_range(double beta_bar) {
  const double deg = rad_to_deg(beta_bar);
  // A small slack so that 30 deg given as 30 (or computed through eq 15) counts as inside.
  return deg >= paper_pile_up_fit_min_deg - 1e-9 && deg <= paper_pile_up_fit_max_deg + 1e-9;
}

std::string paper_pile_up_fit_warning(double beta_bar) {
  if (paper_pile_up_fit_in_range(beta_bar)) return {};
  const double deg = rad_to_deg(beta_bar);
  std::string w = "beta_bar = " + format_number(deg, 6) +
                  " deg is outside the range the paper's pile-up fit gamma_bar = -0.3245 "
                  "tan(beta_bar) + 1.3841 is used in here ([" +
                  format_number(paper_pile_up_fit_min_deg, 3) + ", " +
                  format_number(paper_pile_up_fit_max_deg, 3) + "] deg); the fit is extrapolated";
  if (paper_pile_up_fit(beta_bar) < 1.0) {
    w += " and gives gamma_bar = " + format_number(paper_pile_up_fit(beta_bar), 4) +
         " < 1 (it drops below 1 above 49.8 deg), which is unphysical";
  }
  w += "; pass --pile-up to give gamma";
  return w;
}

double peak_acceleration_asymmetric(double beta_bar, double gamma_bar, double mass, double v0, double rho) {
  return peak_acceleration(beta_bar, gamma_bar, mass, v0, rho);  // eq (17a)
}

double penetration_at_peak_asymmetric(double beta_bar, double gamma_bar, double mass, double rho) {
  return penetration_at_peak(beta_bar, gamma_bar, mass, rho);  // eq (17b)
}

double time_at_peak_asymmetric(double beta_bar, double gamma_bar, double mass, double v0, double rho) {
  return time_at_peak(beta_bar, gamma_bar, mass, v0, rho);  // eq (17d)
}

namespace {
// The free fall of momentum theory with gravity from first contact (theory.hpp).
struct GravityFall {
  double mass, v0, gravity, k;
  GravityFall(double beta, double gamma, double m, double v, double g, double rho)
      : mass(m), v0(v), gravity(g), k(pi * rho * gamma * gamma / (2.0 * std::tan(beta) * std::tan(beta))) {}
  double speed(double t, double h) const { return mass * (v0 + gravity * t) / (mass + k * h * h); }
  // -v' from v = N/D: N' = M g, D' = 2 K h v.
  double deceleration(double t, double h) const {
    const double d = mass + k * h * h, v = mass * (v0 + gravity * t) / d;
    return -(mass * gravity - v * 2.0 * k * h * v) / d;
  }
  double rk4(double t, double h, double dt) const {
    const double k1 = speed(t, h), k2 = speed(t + dt / 2, h + dt / 2 * k1), k3 = speed(t + dt / 2, h + dt / 2 * k2),
                 k4 = speed(t + dt, h + dt * k3);
    return h + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};
}  // namespace

GravityPeak momentum_theory_with_gravity(double beta, double gamma, double mass, double v0, double gravity,
                                         double rho) {
  const GravityFall fall(beta, gamma, mass, v0, gravity, rho);
  // 4000 steps to the peak without gravity: RK4's error is far below the parabola's.
  const double dt = time_at_peak(beta, gamma, mass, v0, rho) / 4000.0;
  double t = 0.0, h = 0.0, h_prev = 0.0;
  double a_prev2 = fall.deceleration(0, 0), a_prev = a_prev2;
  for (long n = 0; n < 1000000; ++n) {
    const double h_new = fall.rk4(t, h, dt), t_new = t + dt;
    const double a = fall.deceleration(t_new, h_new);
    if (n >= 1 && a < a_prev) {
      // The vertex of the parabola through the last three samples (at t - dt, t, t + dt).
      const double denom = a_prev2 - 2 * a_prev + a;
      const double s = denom != 0 ? 0.5 * (a_prev2 - a) / denom : 0.0;  // in steps from t
      GravityPeak p;
      p.t_star = t + s * dt;
      p.a_zmax = a_prev - 0.25 * (a_prev2 - a) * s;
      p.z_star = s >= 0 ? h + s * (h_new - h) : h + s * (h - h_prev);
      p.vz_star = fall.speed(p.t_star, p.z_star);
      p.kappa = p.vz_star / v0;
      return p;
    }
    a_prev2 = a_prev;
    a_prev = a;
    h_prev = h;
    h = h_new;
    t = t_new;
  }
  throw std::runtime_error("momentum_theory_with_gravity: no peak of the deceleration within 250 times eq (1d)'s t*");
}

std::vector<double> momentum_theory_deceleration(double beta, double gamma, double mass, double v0, double gravity,
                                                 const std::vector<double>& times, double rho) {
  const GravityFall fall(beta, gamma, mass, v0, gravity, rho);
  const double dt_max = time_at_peak(beta, gamma, mass, v0, rho) / 4000.0;
  std::vector<double> out;
  out.reserve(times.size());
  double t = 0.0, h = 0.0;
  for (double target : times) {
    if (!(target >= t)) throw std::invalid_argument("momentum_theory_deceleration: times must be >= 0 and ascending");
    const long n = static_cast<long>(std::ceil((target - t) / dt_max));
    for (long i = 0; i < n; ++i) h = fall.rk4(t + (target - t) * i / n, h, (target - t) / n);
    t = target;
    out.push_back(fall.deceleration(t, h));
  }
  return out;
}

void require_wedge_input(const TheoryInput& in) {
  if (in.asymmetric) {
    require_deadrise(in.deadrise_left_deg, "--deadrise-left");
    require_deadrise(in.deadrise_right_deg, "--deadrise-right");
  } else {
    require_deadrise(in.deadrise_deg, "--deadrise");
  }
  require_positive(in.mass, "--mass", "kg/m");
  require_positive(in.v0, "--v0", "m/s");
  require_positive(in.rho, "--rho", "kg/m^3");
}

TheoryResult evaluate_theory(const TheoryInput& in) {
  TheoryResult r;
  r.input = in;
  require_wedge_input(in);
  const double beta_bar = in.asymmetric ? average_deadrise(deg_to_rad(in.deadrise_left_deg), deg_to_rad(in.deadrise_right_deg))
                                        : deg_to_rad(in.deadrise_deg);
  if (in.has_pile_up) {
    require_positive(in.pile_up, "--pile-up", "");
    r.gamma = in.pile_up;
    r.gamma_source = "given";
  } else {
    // Outside its range the fit is not a prediction: it drops below 1 (less than no pile-up) at
    // 49.8 deg and below 0 at 76.8 deg, where a_zmax came out negative with exit status 0.
    if (!paper_pile_up_fit_in_range(beta_bar)) {
      const double deg = rad_to_deg(beta_bar);
      throw std::runtime_error(std::string(in.asymmetric ? "beta_bar (eq 15 of --deadrise-left and --deadrise-right)"
                                                         : "--deadrise") +
                               " = " + format_number(deg, 6) + " deg is outside [" +
                               format_number(paper_pile_up_fit_min_deg, 3) + ", " +
                               format_number(paper_pile_up_fit_max_deg, 3) +
                               "] deg, the range of the paper's pile-up fit gamma = -0.3245 tan(beta) + 1.3841 (it "
                               "gives " + format_number(paper_pile_up_fit(beta_bar), 4) +
                               " there); give the pile-up coefficient with --pile-up GAMMA (Wagner: 1.5708)");
    }
    r.gamma = paper_pile_up_fit(beta_bar);
    r.gamma_source = "paper_fit";
  }
  // The symmetric form reports the given angle exactly, not atan(tan(beta)).
  r.beta_bar_deg = in.asymmetric ? rad_to_deg(beta_bar) : in.deadrise_deg;
  r.shape_factor_s = shape_factor_eq2(beta_bar, r.gamma, in.mass);
  r.shape_factor_st = shape_factor_table2(beta_bar, r.gamma, in.mass);
  r.a_zmax = peak_acceleration_asymmetric(beta_bar, r.gamma, in.mass, in.v0, in.rho);
  r.z_star = penetration_at_peak_asymmetric(beta_bar, r.gamma, in.mass, in.rho);
  r.vz_star = velocity_at_peak(in.v0);
  r.t_star = time_at_peak_asymmetric(beta_bar, r.gamma, in.mass, in.v0, in.rho);
  return r;
}

namespace {

struct Entry {
  const char* name;
  double value;
  const char* unit;
};

std::vector<Entry> theory_entries(const TheoryResult& r) {
  std::vector<Entry> e;
  if (r.input.asymmetric) {
    e.push_back({"beta_left", r.input.deadrise_left_deg, "deg"});
    e.push_back({"beta_right", r.input.deadrise_right_deg, "deg"});
  }
  e.push_back({"beta_bar", r.beta_bar_deg, "deg"});
  e.push_back({"gamma", r.gamma, "-"});
  e.push_back({"mass", r.input.mass, "kg/m"});
  e.push_back({"v0", r.input.v0, "m/s"});
  e.push_back({"rho", r.input.rho, "kg/m^3"});
  e.push_back({"shape_factor_S", r.shape_factor_s, "(kg/m)^-1/2"});
  e.push_back({"shape_factor_ST", r.shape_factor_st, "kg/m"});
  e.push_back({"a_zmax", r.a_zmax, "m/s^2"});
  e.push_back({"z_star", r.z_star, "m"});
  e.push_back({"vz_star", r.vz_star, "m/s"});
  e.push_back({"t_star", r.t_star, "s"});
  return e;
}

}  // namespace

std::string format_theory_text(const TheoryResult& r) {
  std::ostringstream os;
  for (const auto& e : theory_entries(r)) {
    os << e.name << " = " << format_number(e.value, 6) << " " << e.unit << "\n";
  }
  return os.str();
}

std::string format_theory_json(const TheoryResult& r) {
  // Keys match the text output's names; the units go in a parallel "units" object.
  std::ostringstream os;
  const auto entries = theory_entries(r);
  os << "{";
  for (const auto& e : entries) os << "\"" << e.name << "\": " << format_number(e.value, 12) << ", ";
  os << "\"gamma_source\": \"" << r.gamma_source << "\", \"units\": {";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    os << (i ? ", " : "") << "\"" << entries[i].name << "\": \"" << entries[i].unit << "\"";
  }
  os << "}}\n";
  return os.str();
}

}  // namespace plunge::analysis
