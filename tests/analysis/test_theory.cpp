// Theory tests: the paper's Table 2 from its own slopes, eq (1) against a numerical
// integration of the momentum-theory ODE, eq (15)-(17) identities.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analysis/fits.hpp"
#include "analysis/theory.hpp"

using namespace plunge::analysis;

namespace {

struct Table2Row {
  double theta0_deg, slope, s, z_star;
};
// The paper's Table 2: fitted slope k of a_zmax = k v0^2 + c, its S(gamma, beta, M) and z*_theory.
const Table2Row table2[] = {
    {4.0, 12.1638, 2.8392, 0.0190},
    {6.0, 10.0841, 4.1311, 0.0229},
    {8.0, 8.8999, 5.3036, 0.0260},
    {10.0, 7.8668, 6.7880, 0.0294},
};

}  // namespace

TEST(Theory, Table2ShapeFactorFromPaperSlopes) {
  // The paper prints S to 5 significant digits, so its own slopes must give it to 1e-4
  // relative; z*_theory is printed with 4 decimals, truncated (0.022955 -> 0.0229), so it must
  // agree within 1e-4 m.
  for (const auto& row : table2) {
    const double s_t = shape_factor_table2_from_slope(row.slope, 998.2);
    EXPECT_NEAR(s_t / row.s, 1.0, 1e-4) << "theta0 = " << row.theta0_deg;
    const double z = penetration_at_peak_table2(s_t, 998.2);
    EXPECT_NEAR(z, row.z_star, 1e-4) << "theta0 = " << row.theta0_deg;
    EXPECT_GE(z, row.z_star) << "the paper truncates, so its value is not above ours";
    // The eq (2)-(4) form gives the same z* through S = 1/sqrt(S_T).
    const double s = shape_factor_eq2_from_slope(row.slope, 998.2);
    EXPECT_NEAR(s * s * s_t, 1.0, 1e-12);
    EXPECT_NEAR(penetration_at_peak_eq3(s, 998.2), z, 1e-15);
  }
}

TEST(Theory, Table2IsNotReproducedWithRho1000) {
  // S_T is proportional to rho: 1000/998.2 - 1 = 1.8e-3, eighteen times the 1e-4 tolerance
  // above, so Table 2 pins down the density the paper used.
  for (const auto& row : table2) {
    const double s_t = shape_factor_table2_from_slope(row.slope, 1000.0);
    EXPECT_GT(std::abs(s_t / row.s - 1.0), 1e-3) << "theta0 = " << row.theta0_deg;
  }
}

TEST(Theory, TStarCoefficientAt6Degrees) {
  // Section 3.1: S = 4.1311 in eq (4) gives "t* = 0.0245 v_z0", i.e. t* = 0.0245/v_z0;
  // printed with 4 decimals, so within 5e-5 of (16/15) z*.
  const double s_t = 4.1311;
  for (double v0 : {1.0, 2.0, 3.0, 4.0}) {
    EXPECT_NEAR(time_at_peak_table2(s_t, v0) * v0, 0.0245, 5e-5);
  }
  // And z*_theory = 0.0229 m (Fig. 4b) within the truncation of its last digit.
  EXPECT_NEAR(penetration_at_peak_table2(s_t), 0.0229, 1e-4);
}

TEST(Theory, ShapeFactorFormsAgreeWithEq1) {
  // Eqs (2)-(4) with S = gamma/(sqrt(M) tan(beta)), and the Table 2 forms with S_T = 1/S^2,
  // are eq (1a, 1b, 1d) rewritten: equal to round-off (1e-12 relative).
  for (double beta_deg : {5.0, 15.0, 30.0, 45.0}) {
    for (double gamma : {1.0, 1.2, wagner_pile_up}) {
      const double beta = deg_to_rad(beta_deg);
      const double m = 4.6842, v0 = 3.7;
      const double s = shape_factor_eq2(beta, gamma, m);
      const double s_t = shape_factor_table2(beta, gamma, m);
      EXPECT_NEAR(s * s * s_t, 1.0, 1e-12);
      EXPECT_NEAR(shape_factor_table2_from_eq2(s) / s_t, 1.0, 1e-12);
      const double a = peak_acceleration(beta, gamma, m, v0);
      const double z = penetration_at_peak(beta, gamma, m);
      const double t = time_at_peak(beta, gamma, m, v0);
      EXPECT_NEAR(peak_acceleration_eq2(s, v0) / a, 1.0, 1e-12);
      EXPECT_NEAR(penetration_at_peak_eq3(s) / z, 1.0, 1e-12);
      EXPECT_NEAR(time_at_peak_eq4(s, v0) / t, 1.0, 1e-12);
      EXPECT_NEAR(peak_acceleration_table2(s_t, v0) / a, 1.0, 1e-12);
      EXPECT_NEAR(penetration_at_peak_table2(s_t) / z, 1.0, 1e-12);
      EXPECT_NEAR(time_at_peak_table2(s_t, v0) / t, 1.0, 1e-12);
      // The slope of a_zmax in v0^2 gives both shape factors back.
      const double k = a / (v0 * v0);
      EXPECT_NEAR(shape_factor_eq2_from_slope(k) / s, 1.0, 1e-12);
      EXPECT_NEAR(shape_factor_table2_from_slope(k) / s_t, 1.0, 1e-12);
    }
  }
}

TEST(Theory, Eq1AgainstMomentumOde) {
  // Momentum theory without gravity: d/dt[(M + K h^2) v] = 0, K = pi rho gamma^2/(2 tan^2 beta),
  // integrated with RK4 (dt = 1e-7 s, about 23000 steps to the peak; RK4's error ~ dt^4 is far
  // below round-off's effect). The peak of a = 2 K h v^2/(M + K h^2) is located by the parabola
  // through the largest sample and its neighbours. Tolerances: 1e-7 relative for a_zmax and v*
  // (values at a flat maximum: the location error enters squared), 1e-5 for t* and h* (the
  // parabola's vertex has an error of order dt^2 a'''/a'' relative, about 1e-6 here).
  const double beta = deg_to_rad(30.0), gamma = 1.1967, m = 4.6842, v0 = 5.5, rho = 998.2;
  const double tb = std::tan(beta);
  const double kk = pi * rho * gamma * gamma / (2.0 * tb * tb);
  auto accel = [&](double h, double v) { return 2.0 * kk * h * v * v / (m + kk * h * h); };
  const double dt = 1e-7;
  double h = 0.0, v = v0;
  std::vector<double> ts{0.0}, hs{0.0}, vs{v0}, as{0.0};
  for (int step = 1; step <= 60000; ++step) {
    auto rhs = [&](double hh, double vv, double& dh, double& dv) {
      dh = vv;
      dv = -accel(hh, vv);
    };
    double k1h, k1v, k2h, k2v, k3h, k3v, k4h, k4v;
    rhs(h, v, k1h, k1v);
    rhs(h + 0.5 * dt * k1h, v + 0.5 * dt * k1v, k2h, k2v);
    rhs(h + 0.5 * dt * k2h, v + 0.5 * dt * k2v, k3h, k3v);
    rhs(h + dt * k3h, v + dt * k3v, k4h, k4v);
    h += dt / 6.0 * (k1h + 2 * k2h + 2 * k3h + k4h);
    v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    ts.push_back(step * dt);
    hs.push_back(h);
    vs.push_back(v);
    as.push_back(accel(h, v));
  }
  // The integration conserves the momentum it was written from.
  EXPECT_NEAR((m + kk * h * h) * v / (m * v0), 1.0, 1e-10);

  std::size_t k = 0;
  for (std::size_t i = 1; i < as.size(); ++i) {
    if (as[i] > as[k]) k = i;
  }
  ASSERT_GT(k, 0u);
  ASSERT_LT(k + 1, as.size()) << "the peak must lie inside the integrated interval";
  // Parabola through (-dt, 0, dt) about sample k; quadratic interpolation of h and v there.
  const double c = 0.5 * (as[k + 1] - 2.0 * as[k] + as[k - 1]);
  const double b = 0.5 * (as[k + 1] - as[k - 1]);
  const double s = -b / (2.0 * c);  // in units of dt
  auto quad = [&](const std::vector<double>& f) {
    return f[k] + 0.5 * (f[k + 1] - f[k - 1]) * s + 0.5 * (f[k + 1] - 2.0 * f[k] + f[k - 1]) * s * s;
  };
  const double a_peak = as[k] + b * s + c * s * s;
  const double t_peak = ts[k] + s * dt;

  EXPECT_NEAR(a_peak / peak_acceleration(beta, gamma, m, v0, rho), 1.0, 1e-7);
  EXPECT_NEAR(quad(vs) / velocity_at_peak(v0), 1.0, 1e-7);
  EXPECT_NEAR(t_peak / time_at_peak(beta, gamma, m, v0, rho), 1.0, 1e-5);
  EXPECT_NEAR(quad(hs) / penetration_at_peak(beta, gamma, m, rho), 1.0, 1e-5);
}

TEST(Theory, AverageDeadriseLimits) {
  // eq (15): equal angles give that angle (to round-off); the mean is symmetric in L and R;
  // it is the angle whose 1/tan is the mean of the two 1/tan (mean semi-wetted width, eq 14);
  // a vertical side (beta -> 90 deg, whose wetted width does not grow) gives
  // tan(beta_bar) -> 2 tan(beta_other).
  for (double b : {1.0, 10.0, 30.0, 45.0, 80.0}) {
    EXPECT_NEAR(rad_to_deg(average_deadrise(deg_to_rad(b), deg_to_rad(b))), b, 1e-12);
  }
  const double l = deg_to_rad(12.0), r = deg_to_rad(47.0);
  EXPECT_DOUBLE_EQ(average_deadrise(l, r), average_deadrise(r, l));
  const double bb = average_deadrise(l, r);
  EXPECT_NEAR(1.0 / std::tan(bb), 0.5 * (1.0 / std::tan(l) + 1.0 / std::tan(r)), 1e-12);
  EXPECT_GT(bb, l);
  EXPECT_LT(bb, r);
  EXPECT_NEAR(std::tan(average_deadrise(l, deg_to_rad(90.0 - 1e-9))), 2.0 * std::tan(l), 1e-9);
}

TEST(Theory, AveragePileUpInvertsEq17a) {
  // eq (16) is eq (17a) solved for gamma_bar: round trip to 1e-12 relative.
  const double bb = average_deadrise(deg_to_rad(20.0), deg_to_rad(40.0));
  for (double gamma : {0.9, 1.1967, 1.4}) {
    const double a = peak_acceleration_asymmetric(bb, gamma, 4.6842, 5.5);
    EXPECT_NEAR(average_pile_up_from_peak(a, 5.5, 4.6842, bb) / gamma, 1.0, 1e-12);
  }
  // eq (17b, 17d) are eq (1b, 1d) at beta_bar: t* = (16/15) z*/v0.
  EXPECT_NEAR(time_at_peak_asymmetric(bb, 1.2, 4.6842, 5.5) /
                  (16.0 / 15.0 * penetration_at_peak_asymmetric(bb, 1.2, 4.6842) / 5.5),
              1.0, 1e-14);
}

TEST(Theory, PileUpFitRecoveredFromPeaks) {
  // Peaks made with the paper's fit, turned back into gamma_bar by eq (16) and fitted against
  // tan(beta_bar), must return the fit's coefficients (exact data: 1e-10).
  const double m = 4.6842, v0 = 5.5;
  std::vector<double> betas, gammas;
  for (double left : {6.0, 10.0, 15.0, 20.0, 25.0, 30.0}) {
    const double bb = average_deadrise(deg_to_rad(left), deg_to_rad(60.0 - left));
    const double a = peak_acceleration_asymmetric(bb, paper_pile_up_fit(bb), m, v0);
    betas.push_back(bb);
    gammas.push_back(average_pile_up_from_peak(a, v0, m, bb));
  }
  const LinearFit f = fit_pile_up(betas, gammas);
  EXPECT_NEAR(f.slope, -0.3245, 1e-10);
  EXPECT_NEAR(f.intercept, 1.3841, 1e-10);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
}

TEST(Theory, PaperPileUpFitRange) {
  // At 30 deg the fit gives 1.1967 (4 decimals, so 5e-5); it drops below 1 at
  // tan(beta_bar) = 0.3841/0.3245, 49.81 deg.
  EXPECT_NEAR(paper_pile_up_fit(deg_to_rad(30.0)), 1.1967, 5e-5);
  EXPECT_GT(paper_pile_up_fit(deg_to_rad(49.7)), 1.0);
  EXPECT_LT(paper_pile_up_fit(deg_to_rad(49.9)), 1.0);
  EXPECT_TRUE(paper_pile_up_fit_warning(deg_to_rad(20.0)).empty());
  EXPECT_TRUE(paper_pile_up_fit_warning(deg_to_rad(30.0)).empty());
  EXPECT_FALSE(paper_pile_up_fit_warning(deg_to_rad(5.0)).empty());
  const std::string w40 = paper_pile_up_fit_warning(deg_to_rad(40.0));
  EXPECT_NE(w40.find("outside"), std::string::npos);
  EXPECT_EQ(w40.find("< 1"), std::string::npos);
  EXPECT_NE(paper_pile_up_fit_warning(deg_to_rad(55.0)).find("< 1"), std::string::npos);
}

TEST(Theory, ReferenceCaseText) {
  // The closing-note case: 30 deg, M = 4.6842 kg/m, v0 = 5.5 m/s, gamma = 1.1967. Values from
  // eq (1) evaluated by hand with the same constants (6 significant digits printed).
  TheoryInput in;
  in.deadrise_deg = 30.0;
  in.mass = 4.6842;
  in.v0 = 5.5;
  in.pile_up = 1.1967;
  in.has_pile_up = true;
  const TheoryResult r = evaluate_theory(in);
  const double c = std::pow(5.0 / 6.0, 3) * std::sqrt(2.0 * pi * 998.2 / (5.0 * 4.6842));
  EXPECT_NEAR(r.a_zmax, 5.5 * 5.5 * c * 1.1967 / std::tan(pi / 6.0), 1e-9);
  EXPECT_NEAR(r.z_star, std::tan(pi / 6.0) * std::sqrt(2.0 * 4.6842 / (5.0 * pi * 998.2 * 1.1967 * 1.1967)), 1e-15);
  EXPECT_DOUBLE_EQ(r.vz_star, 5.5 * 5.0 / 6.0);
  EXPECT_NEAR(r.t_star, 16.0 / 15.0 * r.z_star / 5.5, 1e-15);
  EXPECT_TRUE(r.warning.empty());
  const std::string text = format_theory_text(r);
  EXPECT_NE(text.find("beta_bar = 30 deg\n"), std::string::npos) << text;
  EXPECT_NE(text.find("gamma = 1.1967 -\n"), std::string::npos) << text;
  EXPECT_NE(text.find("vz_star = 4.58333 m/s\n"), std::string::npos) << text;
  EXPECT_NE(text.find("a_zmax = "), std::string::npos);
  EXPECT_NE(text.find(" m/s^2\n"), std::string::npos);
  const std::string json = format_theory_json(r);
  EXPECT_EQ(json.front(), '{');
  EXPECT_NE(json.find("\"gamma_source\": \"given\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"beta_bar\": 30,"), std::string::npos) << json;
}

TEST(Theory, AsymmetricUsesPaperFit) {
  // 20/40 deg: beta_bar from eq (15) is 26.9 deg, inside the fit's range, gamma from the fit.
  TheoryInput in;
  in.asymmetric = true;
  in.deadrise_left_deg = 20.0;
  in.deadrise_right_deg = 40.0;
  in.mass = 4.6842;
  in.v0 = 5.5;
  const TheoryResult r = evaluate_theory(in);
  const double bb = average_deadrise(deg_to_rad(20.0), deg_to_rad(40.0));
  EXPECT_NEAR(r.beta_bar_deg, rad_to_deg(bb), 1e-12);
  EXPECT_NEAR(r.gamma, -0.3245 * std::tan(bb) + 1.3841, 1e-14);
  EXPECT_EQ(r.gamma_source, "paper_fit");
  EXPECT_TRUE(r.warning.empty());
  const std::string text = format_theory_text(r);
  EXPECT_NE(text.find("beta_left = 20 deg\n"), std::string::npos);
  EXPECT_NE(text.find("beta_right = 40 deg\n"), std::string::npos);
}

TEST(Theory, RejectsBadInput) {
  TheoryInput in;
  in.deadrise_deg = 95.0;
  in.mass = 4.6842;
  in.v0 = 5.5;
  EXPECT_THROW(evaluate_theory(in), std::runtime_error);
  in.deadrise_deg = 30.0;
  in.mass = -1.0;
  EXPECT_THROW(evaluate_theory(in), std::runtime_error);
  in.mass = 4.6842;
  in.v0 = 0.0;
  EXPECT_THROW(evaluate_theory(in), std::runtime_error);
  in.v0 = 5.5;
  EXPECT_NO_THROW(evaluate_theory(in));
}

// Momentum theory with gravity. Without gravity it is eq (1) (the RK4 and the parabola through
// the peak agree to 1e-6); with it the 20-degree wedge of 4.6842 kg/m peaks at kappa = 0.8385 at
// 2 m/s (the value the issue quotes), and the effect fades as g t* / v0 does.
TEST(Theory, MomentumTheoryWithGravityIsEq1WithoutGravity) {
  const double beta = deg_to_rad(20.0), gamma = 1.266, mass = 4.6842;
  for (double v0 : {2.0, 5.5}) {
    const GravityPeak p = momentum_theory_with_gravity(beta, gamma, mass, v0, 0.0);
    EXPECT_NEAR(p.a_zmax / peak_acceleration(beta, gamma, mass, v0), 1.0, 1e-6) << v0;
    EXPECT_NEAR(p.z_star / penetration_at_peak(beta, gamma, mass), 1.0, 1e-6) << v0;
    EXPECT_NEAR(p.t_star / time_at_peak(beta, gamma, mass, v0), 1.0, 1e-6) << v0;
    EXPECT_NEAR(p.kappa, 5.0 / 6.0, 1e-6) << v0;
  }
  const GravityPeak slow = momentum_theory_with_gravity(beta, gamma, mass, 2.0, 9.81);
  EXPECT_NEAR(slow.kappa, 0.8385, 5e-5);
  const GravityPeak fast = momentum_theory_with_gravity(beta, gamma, mass, 6.0, 9.81);
  EXPECT_GT(fast.kappa, 5.0 / 6.0);
  EXPECT_LT(fast.kappa - 5.0 / 6.0, (slow.kappa - 5.0 / 6.0) / 5.0);
}

// The numbers for the asymmetric study at beta_L + beta_R = 40 deg: the paper's fit gives
// gamma_bar / tan(beta_bar) = 3.48, 3.74 and 4.80 for (20, 20), (15, 25) and (10, 30) (printed to
// 3 digits: 5e-3).
TEST(Theory, PaperFitAtAVertexAngleOf140Degrees) {
  const double pairs[3][3] = {{20, 20, 3.48}, {15, 25, 3.74}, {10, 30, 4.80}};
  for (const auto& p : pairs) {
    const double bb = average_deadrise(deg_to_rad(p[0]), deg_to_rad(p[1]));
    EXPECT_NEAR(paper_pile_up_fit(bb) / std::tan(bb), p[2], 5e-3) << p[0] << "/" << p[1];
  }
}
