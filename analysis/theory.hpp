// Closed-form momentum theory of wedge water entry: the paper's section 2.1 (eqs 1-4) and its
// extension to asymmetric wedges in section 3.2.1 (eqs 15-17).
//
// Derivation (von Karman's momentum theory with Wagner's pile-up; kept here because the paper
// prints eqs (1b) and (1d) with tan(beta) under the root and its Table 2 uses a different shape
// factor from eqs (2)-(4)):
//   A wedge of deadrise beta that has penetrated h below the undisturbed free surface wets a
//   half-width c = gamma h / tan(beta), gamma the pile-up coefficient (pi/2 for Wagner). The 2D
//   added mass per metre of span is that of a flat plate of half-width c,
//       m_a = (pi/2) rho c^2 = K h^2,        K = pi rho gamma^2 / (2 tan^2(beta)).
//   Without gravity the vertical momentum is conserved:  (M + K h^2) v = M v0.
//   So v = M v0/(M + K h^2), dh/dt = v, and the deceleration a = -dv/dt = 2 K h v^3/(M v0).
//   d(h v^3)/dh = 0 gives K h*^2 = M/5, hence
//       h*  = tan(beta) sqrt(2 M/(5 pi rho gamma^2))                         eq (1b) = (17b)
//       v*  = M v0/(M + M/5) = (5/6) v0                                       eq (1c)
//       a_zmax = 2 K h* v*^3/(M v0) = (5/6)^3 v0^2 (gamma/tan(beta)) sqrt(2 pi rho/(5 M))  eq (1a)
//   and t(h) = (h + K h^3/(3 M))/v0 gives
//       t*  = (16/15) h*/v0                                                   eq (1d) = (17d)
//   With tan(beta) under the root, (1b) would not agree with (1a) or with (3); (17b)/(17d)
//   put it outside, which is what the derivation gives.
//
// Shape factor. Eqs (2)-(4) write a_zmax = C sqrt(rho) S v0^2 with C = (5/6)^3 sqrt(2 pi/5),
// z* = sqrt(2/(5 pi rho))/S and t* = (16/15) z*/v0; they agree with eq (1) for
//       S = gamma/(sqrt(M) tan(beta))                       (shape_factor_eq2, unit (kg/m)^-1/2)
// The paper's Table 2 instead tabulates
//       S_T = M tan^2(beta)/gamma^2 = 1/S^2                 (shape_factor_table2, unit kg/m)
// (S_T grows with the pitch angle while a_zmax falls, and its slopes give its S column to four
// digits only this way, with rho = 998.2), so in that form
//       a_zmax = (5/6)^3 sqrt(2 pi rho/5) v0^2/sqrt(S_T),   z* = sqrt(2 S_T/(5 pi rho)).
// Both are provided under distinct names; tables use S_T so they compare with the paper.
//
// Units: 2D quantities are per metre of span (M in kg/m), as for the paper's wedges; a 3D body
// enters only through a fitted shape factor.
#pragma once

#include <string>
#include <vector>

namespace plunge::analysis {

// Fresh water at about 20 C; the paper's Table 2 is reproduced with this value, not with 1000.
inline constexpr double default_water_density = 998.2;  // kg/m^3
inline constexpr double pi = 3.14159265358979323846;
// Wagner's pile-up coefficient for small deadrise angles.
inline constexpr double wagner_pile_up = pi / 2.0;
// v* = (5/6) v0, eq (1c); also the theoretical kappa = v_z*/v_z0.
inline constexpr double velocity_ratio_at_peak = 5.0 / 6.0;

double deg_to_rad(double deg);
double rad_to_deg(double rad);

// Symmetric wedge, eq (1a-d). beta in radians, M in kg/m, v0 > 0 downward, rho in kg/m^3.
double peak_acceleration(double beta, double gamma, double mass, double v0,
                         double rho = default_water_density);          // eq (1a) [m/s^2]
double penetration_at_peak(double beta, double gamma, double mass,
                           double rho = default_water_density);        // eq (1b) [m]
double velocity_at_peak(double v0);                                     // eq (1c) [m/s]
double time_at_peak(double beta, double gamma, double mass, double v0,
                    double rho = default_water_density);                // eq (1d) [s]

// Shape factor as eqs (2)-(4) use it: S = gamma/(sqrt(M) tan(beta)).
double shape_factor_eq2(double beta, double gamma, double mass);
double peak_acceleration_eq2(double s, double v0, double rho = default_water_density);  // eq (2)
double penetration_at_peak_eq3(double s, double rho = default_water_density);          // eq (3)
double time_at_peak_eq4(double s, double v0, double rho = default_water_density);      // eq (4)
// S from the slope k of a_zmax = k v0^2 + c (eq 2).
double shape_factor_eq2_from_slope(double k, double rho = default_water_density);

// Shape factor as the paper's Table 2 tabulates it: S_T = M tan^2(beta)/gamma^2 = 1/S^2.
double shape_factor_table2(double beta, double gamma, double mass);
double shape_factor_table2_from_eq2(double s);
double peak_acceleration_table2(double s_t, double v0, double rho = default_water_density);
double penetration_at_peak_table2(double s_t, double rho = default_water_density);
double time_at_peak_table2(double s_t, double v0, double rho = default_water_density);
// S_T from the slope k of a_zmax = k v0^2 + c: S_T = ((5/6)^3 sqrt(2 pi rho/5)/k)^2.
double shape_factor_table2_from_slope(double k, double rho = default_water_density);

// Asymmetric wedge, section 3.2.1.
// eq (15): tan(beta_bar) = 2 tan(bL) tan(bR)/(tan(bL) + tan(bR)), from the mean semi-wetted
// width (eq 13-14). Angles in radians.
double average_deadrise(double beta_left, double beta_right);
// eq (16): the average pile-up coefficient that makes eq (17a) reproduce a measured peak.
double average_pile_up_from_peak(double a_zmax, double v0, double mass, double beta_bar,
                                 double rho = default_water_density);

// The paper's fit of eq (16) over its CFD runs (Fig. 14b): gamma_bar = -0.3245 tan(beta_bar) + 1.3841.
inline constexpr double paper_pile_up_fit_slope = -0.3245;
inline constexpr double paper_pile_up_fit_intercept = 1.3841;
// The range of beta_bar the fit is used in. The paper does not tabulate it; it says only that
// its asymmetric wedges keep a constant vertex angle (with M = 4.6842 kg/m, v0 = 5.5 m/s).
// Assuming that angle is the 120 deg of a symmetric 30-degree wedge, beta_L + beta_R = 60 deg
// and eq (15) gives beta_bar <= 30 deg, with equality for the symmetric wedge. We take 10 deg
// (beta_L = 5.4, beta_R = 54.6 deg) as the lower end of what such a family plausibly covers.
// Outside [10, 30] deg the fit is extrapolated; above about 49.8 deg (tan = 1.1834) it falls
// below 1, less than no pile-up at all.
inline constexpr double paper_pile_up_fit_min_deg = 10.0;
inline constexpr double paper_pile_up_fit_max_deg = 30.0;
double paper_pile_up_fit(double beta_bar);
// True when beta_bar (radians) lies in [paper_pile_up_fit_min_deg, paper_pile_up_fit_max_deg].
bool paper_pile_up_fit_in_range(double beta_bar);
// A warning sentence for beta_bar outside the fit's range; empty when inside.
std::string paper_pile_up_fit_warning(double beta_bar);

// eq (17a-d) are eq (1a-d) with beta_bar and gamma_bar; these name them for readers of 3.2.1.
double peak_acceleration_asymmetric(double beta_bar, double gamma_bar, double mass, double v0,
                                    double rho = default_water_density);   // eq (17a)
double penetration_at_peak_asymmetric(double beta_bar, double gamma_bar, double mass,
                                      double rho = default_water_density); // eq (17b)
double time_at_peak_asymmetric(double beta_bar, double gamma_bar, double mass, double v0,
                               double rho = default_water_density);        // eq (17d)

// Momentum theory with gravity, the peak of a free fall from first contact: the vertical
// momentum of body and added mass grows by the body's weight,
//   (M + K h^2) v = M v0 + M g t,   h' = v,   K = pi rho gamma^2 / (2 tan^2 beta),
// integrated by RK4 (h = 0 at t = 0) until the deceleration a = -v' has peaked. Without gravity
// this is eq (1); with it the body is still accelerated by g, so the peak comes later, deeper and
// at a larger kappa (0.8385 at v0 = 2 m/s for the 20-degree wedge of 4.6842 kg/m, 0.8333 without).
struct GravityPeak {
  double a_zmax = 0.0;   // [m/s^2]
  double t_star = 0.0;   // from contact [s]
  double z_star = 0.0;   // penetration [m]
  double vz_star = 0.0;  // [m/s]
  double kappa = 0.0;    // vz_star / v0
};
GravityPeak momentum_theory_with_gravity(double beta, double gamma, double mass, double v0, double gravity,
                                         double rho = default_water_density);
// The same fall's deceleration -v' at the given times from contact (ascending, >= 0) [m/s^2].
std::vector<double> momentum_theory_deceleration(double beta, double gamma, double mass, double v0, double gravity,
                                                 const std::vector<double>& times, double rho = default_water_density);

// Everything `plunge theory` prints, for one set of inputs.
struct TheoryInput {
  // Either deadrise_deg (symmetric) or both deadrise_left_deg and deadrise_right_deg.
  double deadrise_deg = 0.0;
  double deadrise_left_deg = 0.0;
  double deadrise_right_deg = 0.0;
  bool asymmetric = false;
  double mass = 0.0;           // kg/m
  double v0 = 0.0;             // m/s, downward at first contact
  double pile_up = 0.0;        // gamma; used when has_pile_up
  bool has_pile_up = false;
  double rho = default_water_density;
};

struct TheoryResult {
  TheoryInput input;
  double beta_bar_deg = 0.0;
  double gamma = 0.0;
  std::string gamma_source;    // "given" or "paper_fit"
  std::string warning;         // a note for stderr (empty: evaluate_theory refuses the fit outside its range)
  double shape_factor_s = 0.0;   // eq (2) form
  double shape_factor_st = 0.0;  // Table 2 form
  double a_zmax = 0.0;
  double z_star = 0.0;
  double vz_star = 0.0;
  double t_star = 0.0;
};

// Throws std::runtime_error naming the bad value: a deadrise outside (0, 90) deg, or a mass, v0
// or rho that is not a positive number (the checks every wedge theory shares).
void require_wedge_input(const TheoryInput& input);
// Validates the input (throws std::runtime_error naming the bad value: a deadrise outside
// (0, 90) deg, or outside the pile-up fit's [10, 30] deg without a given pile-up coefficient)
// and evaluates eq (1) or eq (17).
TheoryResult evaluate_theory(const TheoryInput& input);
// `name = value unit`, one per line.
std::string format_theory_text(const TheoryResult& r);
// One JSON object.
std::string format_theory_json(const TheoryResult& r);

}  // namespace plunge::analysis
