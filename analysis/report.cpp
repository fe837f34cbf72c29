// `plunge analyze` (see report.hpp).
#include "analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "analysis/field_plot.hpp"
#include "analysis/plots.hpp"

namespace plunge::analysis {

namespace fs = std::filesystem;

namespace {

std::string num(double v, const char* fmt = "%.6g") {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// "runs/v2" and "runs/v2/history.csv" are both "v2"; "runs/drop_3.csv" is "drop_3".
std::string run_name(const std::string& path) {
  fs::path p(path);
  if (p.filename().empty()) p = p.parent_path();  // trailing slash
  const std::string stem = p.stem().string();
  if ((stem == "history") && p.has_parent_path() && !p.parent_path().filename().empty()) {
    return p.parent_path().filename().string();
  }
  return fs::is_directory(p) ? p.filename().string() : stem;
}

const PeakState& chosen(const AnalyzeReport& r, std::size_t i) {
  return r.options.fit_raw_peaks ? r.peaks[i].raw : r.peaks[i].smoothed;
}

std::string pad(const std::string& s, std::size_t w) {
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

void write_text(const std::string& path, const std::string& text, std::vector<std::string>& files) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
  files.push_back(path);
}

std::string fit_line(const std::string& y, const std::string& x, const LinearFit& f, const char* unit) {
  std::ostringstream os;
  os << "  " << y << " = " << num(f.slope) << " " << x << (f.intercept < 0 ? " - " : " + ")
     << num(std::abs(f.intercept)) << "    R^2 = " << num(f.r2, "%.5f") << "  RMSE = " << num(f.rmse)
     << " " << unit << "  (n = " << f.n << ")\n";
  return os.str();
}

}  // namespace

AnalyzeReport analyze_runs(const AnalyzeOptions& options) {
  if (options.runs.empty()) throw std::runtime_error("analyze: no runs given");
  // The options before the runs: --rho 0 printed NaN shape factors, and --span 2 smoothed over
  // every sample as --span 1 would, silently.
  if (!(options.rho > 0) || !std::isfinite(options.rho))
    throw std::runtime_error("analyze: --rho = " + num(options.rho) + " kg/m^3 must be a positive density");
  const LowessOptions& sm = options.peaks.smoothing;
  if (!(sm.span > 0 && sm.span <= 1))
    throw std::runtime_error("analyze: --span = " + num(sm.span) +
                             " is outside (0, 1]: it is the fraction of the samples after contact that each local "
                             "LOWESS fit uses (the paper: 0.03 to 0.2)");
  if (sm.iterations < 0 || sm.iterations > 100)
    throw std::runtime_error("analyze: --iter = " + std::to_string(sm.iterations) +
                             " is outside [0, 100] (LOWESS robustness iterations: 0 to 3 in practice)");
  if (sm.delta && (!(*sm.delta >= 0) || !std::isfinite(*sm.delta)))
    throw std::runtime_error("analyze: --delta = " + num(*sm.delta) + " s must be a time >= 0");
  for (const auto& run : options.runs)
    if (run.empty()) throw std::runtime_error("analyze: a run name is empty");
  if (!options.setups.empty() && options.setups.size() != options.runs.size())
    throw std::logic_error("analyze_runs: one setup per run, or none");
  AnalyzeReport report;
  report.options = options;
  std::vector<RunPeak> points;
  for (std::size_t i = 0; i < options.runs.size(); ++i) {
    const RunHistory h = read_history(options.runs[i]);
    PeakResult p = extract_peaks(h, options.peaks);
    for (const auto& w : p.warnings) report.warnings.push_back(w);
    const PeakState& s = options.fit_raw_peaks ? p.raw : p.smoothed;
    points.push_back({p.contact.v_z0, s.a_zmax, s.t_star, s.z_star, s.vz_star, s.kappa, s.a_xmax});
    const RunSetup setup = options.setups.empty() ? RunSetup() : options.setups[i];
    report.groups_of.push_back(setup.group);
    report.wedges.push_back(setup.wedge);
    report.theory.push_back(setup.wedge ? std::optional<RunTheory>(run_theory(*setup.wedge, p, s, options.peaks.smoothing,
                                                                                options.rho))
                                        : std::nullopt);
    if (report.theory.back() && !paper_pile_up_fit_in_range(report.theory.back()->beta_bar))
      report.warnings.push_back(run_name(options.runs[i]) + ": " + paper_pile_up_fit_warning(report.theory.back()->beta_bar));
    report.peaks.push_back(std::move(p));
  }
  report.groups = group_series(report.groups_of, points, options.rho);
  report.pile_up = pile_up_study(report.theory);
  const bool fitted = std::any_of(report.groups.begin(), report.groups.end(), [](const GroupSeries& g) { return g.fitted; });
  const bool any_wedge = std::any_of(report.theory.begin(), report.theory.end(), [](const auto& t) { return t.has_value(); });
  if (!fitted && !report.pile_up.present && !any_wedge) {
    throw std::runtime_error("analyze: " + std::to_string(points.size()) +
                             (points.size() == 1 ? " run given" : " runs given, none of two speeds in one group") +
                             "; the fits against v0 need at least 2 runs with different v_z0 (the paper uses 4), and a "
                             "single run is compared with theory only when its case.toml is beside it and its body is a wedge");
  }
  for (const GroupSeries& g : report.groups) {
    if (g.fitted && g.runs.size() == 2)
      report.warnings.push_back((g.label.empty() ? std::string("2 runs") : "group " + g.label + ": 2 runs") +
                                ": each straight-line fit passes through both, so R^2 = 1 and RMSE = 0 say nothing");
  }
  return report;
}

namespace {

std::string group_name(const std::string& label) { return label.empty() ? "all runs" : label; }

// The fitted groups' lines of the terminal report.
void format_group(std::ostringstream& os, const GroupSeries& g, bool named) {
  const SeriesFits& f = g.fits;
  os << "\nfits" << (named ? " of " + g.label : std::string()) << " (least squares with intercept):\n";
  os << fit_line("a_zmax", "v0^2", f.az_vs_v0sq, "m/s^2");
  os << fit_line("t_star", "/v0", f.tstar_vs_inv_v0, "s");
  os << fit_line("vz_star", "v0", f.vzstar_vs_v0, "m/s");
  if (f.has_axmax) os << fit_line("a_xmax", "v0", f.axmax_vs_v0, "m/s^2");
  os << "shape factor from the a_zmax slope (rho = " << num(f.rho) << " kg/m^3):\n";
  os << "  S_T = " << num(f.shape_factor_st, "%.5g") << " kg/m      (the paper's Table 2 form, M tan^2(beta)/gamma^2)\n";
  os << "  S   = " << num(f.shape_factor_s, "%.5g") << " (kg/m)^-1/2  (eq (2)-(4) form, 1/sqrt(S_T))\n";
  os << "theory from S_T against the runs:\n";
  auto theory_line = [&](const std::string& lhs, const std::string& rmse_name, double rmse_value, const char* unit) {
    os << "  " << pad(lhs, 34) << "RMSE of " << pad(rmse_name, 8) << "= " << num(rmse_value, "%.4g")
       << (*unit ? " " : "") << unit << "\n";
  };
  theory_line("z_star_theory  = " + num(f.z_star_theory, "%.5g") + " m", "z_star", f.rmse_z_star, "m");
  theory_line("t_star_theory  = " + num(16.0 / 15.0 * f.z_star_theory, "%.5g") + "/v0 s", "t_star", f.rmse_t_star, "s");
  theory_line("vz_star_theory = 5/6 v0 m/s", "vz_star", f.rmse_vz_star, "m/s");
  theory_line("kappa_theory   = 5/6", "kappa", f.rmse_kappa, "");
}

// A text field of a CSV table, quoted as RFC 4180 has it when it holds a comma, a quote or a line
// break: a sweep over two keys names its points "deadrise_deg=20,asymmetry_deg=5".
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// One row of a CSV table: every text field through csv_field, every number in %.10g, so no
// writer can forget the quoting.
class CsvRow {
 public:
  CsvRow& text(const std::string& field) {
    next() << csv_field(field);
    return *this;
  }
  CsvRow& number(double v) {
    next() << num(v, "%.10g");
    return *this;
  }
  CsvRow& count(std::size_t n) {
    next() << n;
    return *this;
  }
  std::string line() const { return os_.str() + "\n"; }

 private:
  std::ostringstream& next() {
    if (fields_++ > 0) os_ << ",";
    return os_;
  }
  std::ostringstream os_;
  int fields_ = 0;
};

std::string percent(double ratio_minus_one) { return num(100.0 * ratio_minus_one, "%+.2f") + "%"; }

// kappa over the instants at which the smoothed a_z is within peak_band of its maximum.
std::string band_text(const PeakBand& b) { return num(b.kappa_lo, "%.3f") + "-" + num(b.kappa_hi, "%.3f"); }

}  // namespace

std::string format_report(const AnalyzeReport& r) {
  std::ostringstream os;
  const char* which = r.options.fit_raw_peaks ? "raw" : "smoothed";
  const auto& sm = r.options.peaks.smoothing;
  os << "peaks (" << which << " signal; LOWESS span " << num(sm.span) << ", " << sm.iterations
     << " robustness iterations; t, z from first contact; a_z is the body's acceleration):\n";
  const std::size_t w = 11;
  const char* heads[] = {"run", "v_z0", "a_zmax_raw", "a_zmax_sm", "t_star", "z_star", "vz_star",
                         "kappa", "theta_star", "vx_star", "a_xmax", "delay"};
  const char* units[] = {"", "[m/s]", "[m/s^2]", "[m/s^2]", "[s]", "[m]", "[m/s]", "[-]", "[deg]",
                         "[m/s]", "[m/s^2]", "[s]"};
  std::size_t name_w = 8;
  for (const auto& p : r.peaks) name_w = std::max(name_w, run_name(p.source).size() + 2);
  for (std::size_t c = 0; c < 12; ++c) os << pad(heads[c], c == 0 ? name_w : w);
  os << "\n";
  for (std::size_t c = 0; c < 12; ++c) os << pad(units[c], c == 0 ? name_w : w);
  os << "\n";
  for (std::size_t i = 0; i < r.peaks.size(); ++i) {
    const auto& p = r.peaks[i];
    const auto& s = chosen(r, i);
    const double v[] = {p.contact.v_z0, p.raw.a_zmax, p.smoothed.a_zmax, s.t_star, s.z_star,
                        s.vz_star, s.kappa, s.theta, s.vx, s.a_xmax, s.delay};
    os << pad(run_name(p.source), name_w);
    for (double x : v) os << pad(num(x, "%.5g"), w);
    os << "\n";
  }
  const bool named = r.groups.size() > 1;
  for (const GroupSeries& g : r.groups)
    if (g.fitted) format_group(os, g, named);

  const bool any_wedge = std::any_of(r.theory.begin(), r.theory.end(), [](const auto& t) { return t.has_value(); });
  if (any_wedge) {
    os << "\nmomentum theory beside the wedge runs (gamma from the paper's fit at beta_bar; eq (1)/(17) without\n"
          "gravity, and the same theory with gravity; gamma_bar is eq (16) of the run's peak; the LOWESS bias is the\n"
          "smoothing's error on the peak of the theory's pulse sampled as the run is):\n";
    const char* th[] = {"run", "beta_bar", "gamma", "a_zmax", "eq_(1a)", "error", "a_zmax_g", "t_star_g", "z_star_g",
                        "kappa", "kappa_1%", "kappa_g", "gamma_bar", "LOWESS"};
    const char* tu[] = {"", "[deg]", "[-]", "[m/s^2]", "[m/s^2]", "", "[m/s^2]", "[s]", "[m]", "[-]", "band", "[-]", "[-]", "bias"};
    // Each column's width: the run's name, then w, and the band ("0.797-0.865") three wider.
    std::size_t width[14];
    for (std::size_t c = 0; c < 14; ++c) width[c] = c == 0 ? name_w : (c == 10 ? w + 3 : w);
    for (std::size_t c = 0; c < 14; ++c) os << pad(th[c], width[c]);
    os << "\n";
    for (std::size_t c = 0; c < 14; ++c) os << pad(tu[c], width[c]);
    os << "\n";
    for (std::size_t i = 0; i < r.peaks.size(); ++i) {
      if (!r.theory[i]) continue;
      const RunTheory& t = *r.theory[i];
      const PeakState& s = chosen(r, i);
      const std::string cells[14] = {run_name(r.peaks[i].source), num(rad_to_deg(t.beta_bar), "%.4g"),
                                     num(t.gamma_fit, "%.4g"), num(s.a_zmax, "%.5g"), num(t.a_zmax, "%.5g"),
                                     percent(s.a_zmax / t.a_zmax - 1), num(t.gravity.a_zmax, "%.5g"),
                                     num(t.gravity.t_star, "%.4g"), num(t.gravity.z_star, "%.4g"), num(s.kappa, "%.4f"),
                                     band_text(r.peaks[i].band), num(t.gravity.kappa, "%.4f"), num(t.gamma_bar, "%.4f"),
                                     percent(t.lowess_bias)};
      for (std::size_t c = 0; c < 14; ++c) os << pad(cells[c], width[c]);
      os << "\n";
    }
  }
  if (r.peaks.size() == 1 && r.theory[0]) {
    // One run (the main job): its peak beside momentum theory, quantity by quantity.
    const RunTheory& t = *r.theory[0];
    const PeakState& s = chosen(r, 0);
    const double v0 = r.peaks[0].contact.v_z0;
    os << "\nthe run against von Karman's momentum theory, eq (1) with the paper's gamma = " << num(t.gamma_fit, "%.4g")
       << " at beta = " << num(rad_to_deg(t.beta_bar), "%.4g") << " deg, and the same theory with gravity:\n"
       << "  " << pad("", 16) << pad("run", 12) << pad("eq (1)", 12) << pad("run/eq (1)", 12) << "with gravity\n";
    auto row = [&](const char* name, double run, double eq1, double grav, double scale) {
      os << "  " << pad(name, 16) << pad(num(run * scale, "%.5g"), 12) << pad(num(eq1 * scale, "%.5g"), 12)
         << pad(percent(run / eq1 - 1), 12) << num(grav * scale, "%.5g") << "\n";
    };
    row("a_zmax [m/s^2]", s.a_zmax, t.a_zmax, t.gravity.a_zmax, 1);
    row("t* [ms]", s.t_star, t.t_star, t.gravity.t_star, 1e3);
    row("z* [mm]", s.z_star, t.z_star, t.gravity.z_star, 1e3);
    row("v_z* [m/s]", s.vz_star, velocity_ratio_at_peak * v0, t.gravity.vz_star, 1);
    row("kappa [-]", s.kappa, velocity_ratio_at_peak, t.gravity.kappa, 1);
    os << "  (v_z0 = " << num(v0, "%.5g") << " m/s at first contact; a_zmax is the body's acceleration, read from the "
       << (r.options.fit_raw_peaks ? "raw signal" : "LOWESS curve") << ", whose bias on the theory's peak sampled as the run is "
       << percent(t.lowess_bias) << ";\n   the LOWESS curve is within " << num(100 * peak_band, "%.3g") << "% of its maximum from t* = "
       << num(r.peaks[0].band.t_star_lo * 1e3, "%.4g") << " to " << num(r.peaks[0].band.t_star_hi * 1e3, "%.4g")
       << " ms, kappa " << band_text(r.peaks[0].band) << ")\n";
  }
  if (r.pile_up.present) {
    const PileUpStudy& p = r.pile_up;
    os << "\naverage pile-up coefficient against the average deadrise (eq (16) per run, Fig. 14b):\n"
       << "  gamma_bar = " << num(p.fit.slope, "%.4f") << " tan(beta_bar) " << (p.fit.intercept < 0 ? "- " : "+ ")
       << num(std::abs(p.fit.intercept), "%.4f") << "    R^2 = " << num(p.fit.r2, "%.4f") << "  (n = " << p.fit.n << ")\n"
       << "  the paper: gamma_bar = " << num(paper_pile_up_fit_slope, "%.4f") << " tan(beta_bar) + "
       << num(paper_pile_up_fit_intercept, "%.4f") << "\n"
       << "  largest difference over tan(beta_bar) in [" << num(p.tan_lo, "%.4f") << ", " << num(p.tan_hi, "%.4f")
       << "]: " << num(p.largest_difference, "%.4f") << "\n";
  }
  return os.str();
}

namespace {

// Table 2's columns for the fitted groups: the fit, S_T (the paper's S), z*_theory, RMSE of z*.
void write_table2(const AnalyzeReport& r, const std::string& csv, const std::string& md, std::vector<std::string>& files) {
  std::ostringstream c, m;
  c << "group,runs,slope[m],intercept[m/s2],r2,S_T[kg/m],S[(kg/m)^-1/2],z_star_theory[m],rmse_z_star[m]\n";
  m << "| group | runs | fit of a_zmax [m/s^2] | R^2 | S_T [kg/m] (the paper's S) | S [(kg/m)^-1/2] (eq 2) | "
       "z*_theory [m] | RMSE of z* [m] |\n|---|---|---|---|---|---|---|---|\n";
  for (const GroupSeries& g : r.groups) {
    if (!g.fitted) continue;
    const SeriesFits& f = g.fits;
    CsvRow row;
    row.text(group_name(g.label)).count(g.runs.size());
    for (double v : {f.az_vs_v0sq.slope, f.az_vs_v0sq.intercept, f.az_vs_v0sq.r2, f.shape_factor_st, f.shape_factor_s,
                     f.z_star_theory, f.rmse_z_star})
      row.number(v);
    c << row.line();
    m << "| " << group_name(g.label) << " | " << g.runs.size() << " | " << num(f.az_vs_v0sq.slope, "%.4f") << " v0^2 "
      << (f.az_vs_v0sq.intercept < 0 ? "- " : "+ ") << num(std::abs(f.az_vs_v0sq.intercept), "%.4f") << " | "
      << num(f.az_vs_v0sq.r2, "%.4f") << " | " << num(f.shape_factor_st, "%.4f") << " | " << num(f.shape_factor_s, "%.4f")
      << " | " << num(f.z_star_theory, "%.4f") << " | " << num(f.rmse_z_star, "%.4f") << " |\n";
  }
  write_text(csv, c.str(), files);
  write_text(md, m.str(), files);
}

// A curve fn(x) on [a, b].
template <class Fn>
PlotSeries curve(double a, double b, Fn&& fn, int samples = 100) {
  PlotSeries s;
  for (int k = 0; k <= samples; ++k) {
    const double x = a + (b - a) * k / samples;
    s.x.push_back(x);
    s.y.push_back(fn(x));
  }
  return s;
}

PlotSeries scatter(std::vector<double> x, std::vector<double> y, std::string label, int color) {
  PlotSeries s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = PlotSeries::Style::points;
  s.label = std::move(label);
  s.color = color;
  return s;
}

// The runs' kappa with the 1% band of each smoothed peak as a bar (PeakBand): how far the peak's instant,
// and kappa with it, can move on that signal.
// What the bars are, for a legend or a title: nothing with --raw, which draws none.
std::string band_note(const AnalyzeReport& r) {
  return r.options.fit_raw_peaks ? std::string() : std::string(" (bars: within 1% of the peak)");
}

PlotSeries with_band(PlotSeries s, const AnalyzeReport& r, const std::vector<std::size_t>& runs) {
  if (r.options.fit_raw_peaks) return s;  // the band is the smoothed peak's
  for (std::size_t i : runs) {
    s.y_lo.push_back(r.peaks[i].band.kappa_lo);
    s.y_hi.push_back(r.peaks[i].band.kappa_hi);
  }
  return s;
}

PlotSeries styled(PlotSeries s, std::string label, int color, PlotSeries::Style style = PlotSeries::Style::line) {
  s.label = std::move(label);
  s.color = color;
  s.style = style;
  return s;
}

// a_z(t) of the given runs, raw (thin) and smoothed; for a single wedge run, eq (1)'s a_zmax and
// t* as dashed lines, for several a mark at each run's (t*, a_zmax) of eq (1).
PlotSpec az_histories(const AnalyzeReport& r, const std::vector<std::size_t>& runs, const std::string& title,
                      const std::vector<std::string>& labels) {
  PlotSpec spec;
  spec.title = title;
  spec.x_label = "t from first contact [s]";
  spec.y_label = "a#dz#u [m/s#u2#d]";
  std::vector<double> tt, at;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::size_t i = runs[k];
    const int colour = static_cast<int>(k);
    PlotSeries raw;
    raw.x = r.peaks[i].t_from_contact;
    raw.y = r.peaks[i].az;
    raw.width = 0.6;
    raw.color = colour;
    PlotSeries smooth;
    smooth.x = r.peaks[i].t_from_contact;
    smooth.y = r.peaks[i].az_smoothed;
    smooth.color = colour;
    smooth.label = labels[k];
    spec.series.push_back(std::move(raw));
    spec.series.push_back(std::move(smooth));
    if (r.theory[i]) {
      tt.push_back(r.theory[i]->t_star);
      at.push_back(r.theory[i]->a_zmax);
    }
  }
  if (runs.size() == 1 && r.theory[runs[0]]) {
    const RunTheory& t = *r.theory[runs[0]];
    const double t_end = r.peaks[runs[0]].t_from_contact.back();
    PlotSeries level;
    level.x = {0.0, t_end};
    level.y = {t.a_zmax, t.a_zmax};
    spec.series.push_back(styled(level, "eq (1a): a#dz,max#u = " + num(t.a_zmax, "%.4g") + " m/s#u2#d", 1,
                                 PlotSeries::Style::dashed));
    PlotSeries when;
    when.x = {t.t_star, t.t_star};
    when.y = {0.0, t.a_zmax};
    spec.series.push_back(styled(when, "eq (1d): t* = " + num(1e3 * t.t_star, "%.4g") + " ms", 2, PlotSeries::Style::dashed));
  } else if (!tt.empty()) {
    spec.series.push_back(scatter(tt, at, "eq (1a), (1d): (t*, a#dz,max#u)", 7));
  }
  spec.y_headroom = 0.2;
  return spec;
}

}  // namespace

void write_report_files(AnalyzeReport& r) {
  const std::string dir = r.options.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot create the output directory");
  auto at = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
  const std::size_t n = r.peaks.size();

  {
    std::ostringstream os;
    os << "run,group,source,t_contact[s],v_z0[m/s]";
    for (const char* k : {"raw", "smoothed"}) {
      for (const char* q : {"a_zmax[m/s2]", "t_star[s]", "z_star[m]", "vz_star[m/s]", "kappa[-]",
                            "theta_star[deg]", "vx_star[m/s]", "a_xmax[m/s2]", "delay[s]"}) {
        os << "," << k << "_" << q;
      }
    }
    os << ",band_t_star_lo[s],band_t_star_hi[s],band_kappa_lo[-],band_kappa_hi[-]\n";
    for (std::size_t i = 0; i < n; ++i) {
      const PeakResult& p = r.peaks[i];
      CsvRow row;
      row.text(run_name(p.source)).text(r.groups_of[i]).text(p.source).number(p.contact.t).number(p.contact.v_z0);
      for (const PeakState* s : {&p.raw, &p.smoothed}) {
        for (double v : {s->a_zmax, s->t_star, s->z_star, s->vz_star, s->kappa, s->theta, s->vx,
                         s->a_xmax, s->delay}) {
          row.number(v);
        }
      }
      for (double v : {p.band.t_star_lo, p.band.t_star_hi, p.band.kappa_lo, p.band.kappa_hi}) row.number(v);
      os << row.line();
    }
    write_text(at("peaks.csv"), os.str(), r.files);
  }
  {
    std::ostringstream fits, summary;
    fits << "group,fit,slope,intercept,r2,rmse,n\n";
    summary << "group,name,value,unit\n";
    for (const GroupSeries& g : r.groups) {
      if (!g.fitted) continue;
      const SeriesFits& f = g.fits;
      auto row = [&](const char* name, const LinearFit& lf) {
        fits << CsvRow().text(g.label).text(name).number(lf.slope).number(lf.intercept).number(lf.r2).number(lf.rmse)
                    .count(lf.n).line();
      };
      row("a_zmax_vs_v0sq", f.az_vs_v0sq);
      row("t_star_vs_inv_v0", f.tstar_vs_inv_v0);
      row("vz_star_vs_v0", f.vzstar_vs_v0);
      if (f.has_axmax) row("a_xmax_vs_v0", f.axmax_vs_v0);
      const std::pair<const char*, std::pair<double, const char*>> values[] = {
          {"rho", {f.rho, "kg/m^3"}},           {"shape_factor_ST", {f.shape_factor_st, "kg/m"}},
          {"shape_factor_S", {f.shape_factor_s, "(kg/m)^-1/2"}}, {"z_star_theory", {f.z_star_theory, "m"}},
          {"rmse_z_star", {f.rmse_z_star, "m"}}, {"rmse_t_star", {f.rmse_t_star, "s"}},
          {"rmse_vz_star", {f.rmse_vz_star, "m/s"}}, {"rmse_kappa", {f.rmse_kappa, "-"}}};
      for (const auto& [name, v] : values) summary << CsvRow().text(g.label).text(name).number(v.first).text(v.second).line();
    }
    if (r.pile_up.present) {
      const PileUpStudy& p = r.pile_up;
      fits << CsvRow().text("pile_up").text("gamma_bar_vs_tan_beta_bar").number(p.fit.slope).number(p.fit.intercept)
                  .number(p.fit.r2).number(p.fit.rmse).count(p.fit.n).line();
      for (const auto& [name, v] : {std::pair<const char*, double>{"tan_beta_bar_lo", p.tan_lo},
                                    {"tan_beta_bar_hi", p.tan_hi},
                                    {"largest_difference_from_paper_fit", p.largest_difference}})
        summary << CsvRow().text("pile_up").text(name).number(v).text("-").line();
    }
    write_text(at("fits.csv"), fits.str(), r.files);
    write_text(at("summary.csv"), summary.str(), r.files);
  }
  {
    std::ostringstream os;
    os << "run,group,v_z0[m/s],z_star[m],z_star_theory[m],t_star[s],t_star_theory[s],vz_star[m/s],"
          "vz_star_theory[m/s],kappa[-],kappa_theory[-],beta_bar[deg],gamma_fit[-],a_zmax[m/s2],a_zmax_eq1a[m/s2],"
          "t_star_eq1d[s],z_star_eq1b[m],a_zmax_gravity[m/s2],t_star_gravity[s],z_star_gravity[m],kappa_gravity[-],"
          "gamma_bar_eq16[-],lowess_peak_bias[-]\n";
    std::vector<double> zt(n, std::nan("")), tt(n, std::nan("")), vt(n, std::nan(""));
    for (const GroupSeries& g : r.groups) {
      if (!g.fitted) continue;
      for (std::size_t k = 0; k < g.runs.size(); ++k) {
        zt[g.runs[k]] = g.fits.z_star_theory;
        tt[g.runs[k]] = g.fits.t_star_theory[k];
        vt[g.runs[k]] = g.fits.vz_star_theory[k];
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto& s = chosen(r, i);
      const double nan = std::nan("");
      const RunTheory t = r.theory[i].value_or(RunTheory());
      const bool has = r.theory[i].has_value();
      CsvRow row;
      row.text(run_name(r.peaks[i].source)).text(r.groups_of[i]);
      for (double v : {r.peaks[i].contact.v_z0, s.z_star, zt[i], s.t_star, tt[i], s.vz_star, vt[i], s.kappa,
                       velocity_ratio_at_peak, has ? rad_to_deg(t.beta_bar) : nan, has ? t.gamma_fit : nan, s.a_zmax,
                       has ? t.a_zmax : nan, has ? t.t_star : nan, has ? t.z_star : nan, has ? t.gravity.a_zmax : nan,
                       has ? t.gravity.t_star : nan, has ? t.gravity.z_star : nan, has ? t.gravity.kappa : nan,
                       has ? t.gamma_bar : nan, has ? t.lowess_bias : nan})
        row.number(v);
      os << row.line();
    }
    write_text(at("theory.csv"), os.str(), r.files);
  }
  const bool fitted = std::any_of(r.groups.begin(), r.groups.end(), [](const GroupSeries& g) { return g.fitted; });
  if (fitted) write_table2(r, at("table2.csv"), at("table2.md"), r.files);
  if (!r.options.plots) return;

  auto save = [&](PlotSpec& spec, const std::string& name) {
    write_png_plot(spec, at(name));
    r.files.push_back(at(name));
  };
  const std::string peaks_of = r.options.fit_raw_peaks ? " (raw peaks)" : " (smoothed peaks)";
  const std::string span = "LOWESS span " + num(r.options.peaks.smoothing.span);
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;

  // Fig. 3a: every run's a_z history, labelled by its group and v0.
  {
    std::vector<std::string> labels;
    for (std::size_t i : all)
      labels.push_back((r.groups.size() > 1 ? r.groups_of[i] + ", " : std::string()) + "v#dz0#u = " +
                       num(r.peaks[i].contact.v_z0, "%.3g") + " m/s");
    PlotSpec spec = az_histories(r, all, "Fig. 3a: a#dz#u(t), raw (thin) and " + span, labels);
    save(spec, "fig3a_az_history.png");
  }

  if (fitted) {
    // Figs 3b and 4a-d: each fitted group's points, its fit, eq (2)-(4) from its S_T, and
    // momentum theory with gravity for its wedge.
    const auto spec = [](const char* title, const char* x_label, const char* y_label, PlotSpec::Legend legend,
                         double headroom) {
      PlotSpec p;
      p.title = title;
      p.x_label = x_label;
      p.y_label = y_label;
      p.legend = legend;
      p.y_headroom = headroom;
      return p;
    };
    const auto left = PlotSpec::Legend::top_left, right = PlotSpec::Legend::top_right;
    PlotSpec f3b = spec("Fig. 3b: a#dz,max#u against v#dz0#u#u2#d", "v#dz0#u#u2#d [m#u2#d/s#u2#d]",
                        "a#dz,max#u [m/s#u2#d]", left, 0.05);
    // t* in ms and z* in mm: in s and m PLplot labels the axis "(x10#u-3#d)".
    PlotSpec f4a = spec("Fig. 4a: t* against 1/v#dz0#u", "1/v#dz0#u [s/m]", "t* [ms]", left, 0.05);
    PlotSpec f4b = spec("Fig. 4b: z* against v#dz0#u", "v#dz0#u [m/s]", "z* [mm]", right, 0.5);
    PlotSpec f4c = spec("Fig. 4c: v#dz#u* against v#dz0#u", "v#dz0#u [m/s]", "v#dz#u* [m/s]", left, 0.05);
    PlotSpec f4d = spec("Fig. 4d: #gk = v#dz#u*/v#dz0#u against v#dz0#u", "v#dz0#u [m/s]", "#gk [-]", right, 0.6);
    int colour = 0;
    double vmax_all = 0;
    for (const GroupSeries& g : r.groups)
      if (g.fitted) vmax_all = std::max(vmax_all, r.peaks[g.runs.back()].contact.v_z0);
    for (const GroupSeries& g : r.groups) {
      if (!g.fitted) continue;
      const SeriesFits& f = g.fits;
      const std::string who = r.groups.size() > 1 ? g.label + ": " : std::string();
      std::vector<double> v0, v0sq, inv, az, ts, zs, vs, kap;
      for (std::size_t i : g.runs) {
        const PeakState& s = chosen(r, i);
        const double v = r.peaks[i].contact.v_z0;
        v0.push_back(v);
        v0sq.push_back(v * v);
        inv.push_back(1 / v);
        az.push_back(s.a_zmax);
        ts.push_back(1e3 * s.t_star);
        zs.push_back(1e3 * s.z_star);
        vs.push_back(s.vz_star);
        kap.push_back(s.kappa);
      }
      const double vmin = v0.front(), vmax = v0.back();
      const int c = colour;
      const int ct = colour + 1;
      colour += 3;
      f3b.series.push_back(scatter(v0sq, az, who + "runs" + peaks_of, c));
      f3b.series.push_back(styled(curve(0.0, vmax * vmax * 1.05, [&](double x) { return f.az_vs_v0sq(x); }),
                                  who + "fit " + num(f.az_vs_v0sq.slope, "%.5g") + " v#dz0#u#u2#d " +
                                      (f.az_vs_v0sq.intercept < 0 ? "- " : "+ ") +
                                      num(std::abs(f.az_vs_v0sq.intercept), "%.4g") + ", S#dT#u = " +
                                      num(f.shape_factor_st, "%.4g") + " kg/m",
                                  c));
      f4a.series.push_back(scatter(inv, ts, who + "runs", c));
      f4a.series.push_back(styled(curve(0.0, 1.05 / vmin, [&](double x) { return 1e3 * 16.0 / 15.0 * f.z_star_theory * x; }),
                                  who + "eq (4) with S#dT#u: " + num(1e3 * 16.0 / 15.0 * f.z_star_theory, "%.4g") + "/v#dz0#u",
                                  c, PlotSeries::Style::dashed));
      f4b.series.push_back(scatter(v0, zs, who + "runs", c));
      f4b.series.push_back(styled(curve(0.0, 1.05 * vmax_all, [&](double) { return 1e3 * f.z_star_theory; }),
                                  who + "eq (3) with S#dT#u: " + num(1e3 * f.z_star_theory, "%.4g") + " mm", c,
                                  PlotSeries::Style::dashed));
      f4c.series.push_back(scatter(v0, vs, who + "runs", c));
      f4d.series.push_back(with_band(scatter(v0, kap, who + "runs" + band_note(r), c), r, g.runs));
      const std::optional<WedgeSetup>& wedge = r.wedges[g.runs.front()];
      if (wedge) {
        // Momentum theory with gravity over the group's speeds (the paper's gamma at beta_bar).
        const double beta = average_deadrise(wedge->beta_left, wedge->beta_right), gamma = paper_pile_up_fit(beta);
        const double lo = 0.9 * vmin, hi = 1.05 * vmax;
        std::vector<GravityPeak> gp;
        std::vector<double> vg;
        for (int k = 0; k <= 40; ++k) {
          vg.push_back(lo + (hi - lo) * k / 40);
          gp.push_back(momentum_theory_with_gravity(beta, gamma, wedge->mass, vg.back(), wedge->gravity, r.options.rho));
        }
        auto line = [&](auto&& x_of, auto&& y_of) {
          PlotSeries s;
          for (std::size_t k = 0; k < vg.size(); ++k) {
            s.x.push_back(x_of(vg[k]));
            s.y.push_back(y_of(gp[k]));
          }
          return s;
        };
        const std::string lbl = who + "momentum theory with gravity, #gg = " + num(gamma, "%.4g");
        f3b.series.push_back(styled(line([](double v) { return v * v; }, [](const GravityPeak& p) { return p.a_zmax; }),
                                    lbl, ct, PlotSeries::Style::dashed));
        f4a.series.push_back(styled(line([](double v) { return 1 / v; }, [](const GravityPeak& p) { return 1e3 * p.t_star; }),
                                    lbl, ct));
        f4b.series.push_back(styled(line([](double v) { return v; }, [](const GravityPeak& p) { return 1e3 * p.z_star; }), lbl, ct));
        f4c.series.push_back(styled(line([](double v) { return v; }, [](const GravityPeak& p) { return p.vz_star; }), lbl, ct));
        f4d.series.push_back(styled(line([](double v) { return v; }, [](const GravityPeak& p) { return p.kappa; }), lbl, ct));
      }
    }
    f4c.series.push_back(styled(curve(0.0, 1.05 * vmax_all, [](double x) { return velocity_ratio_at_peak * x; }),
                                "eq (1c): 5/6 v#dz0#u", 2, PlotSeries::Style::dashed));
    f4d.series.push_back(styled(curve(0.0, 1.05 * vmax_all, [](double) { return velocity_ratio_at_peak; }),
                                "eq (1c): 5/6, no gravity", 2, PlotSeries::Style::dashed));
    save(f3b, "fig3b_azmax_vs_v0sq.png");
    save(f4a, "fig4a_tstar_vs_inv_v0.png");
    save(f4b, "fig4b_zstar_vs_v0.png");
    save(f4c, "fig4c_vzstar_vs_v0.png");
    save(f4d, "fig4d_kappa_vs_v0.png");
  }

  // The water and the pressure around each wedge at its a_z peak, where the run kept them
  // ([output] snapshot_at_peak = "a_z": RUN/peak_a_z/fields/). The window spans twice the
  // wetted width of momentum theory at the peak on either side.
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.theory[i]) continue;
    const fs::path folder = fs::is_directory(r.peaks[i].source) ? fs::path(r.peaks[i].source) : fs::path(r.peaks[i].source).parent_path();
    const fs::path fields = folder / "peak_a_z" / "fields";
    if (!fs::is_directory(fields)) continue;
    std::string snapshot;
    for (const auto& e : fs::directory_iterator(fields))
      if (e.path().extension() == ".h5") snapshot = e.path().string();
    if (snapshot.empty()) continue;
    const WedgeSetup& w = *r.wedges[i];
    const RunTheory& t = *r.theory[i];
    const double depth = std::max(chosen(r, i).z_star, t.z_star);
    FieldPlotSpec spec;
    spec.x0 = -2.0 * t.gamma_fit * depth / std::tan(w.beta_left);
    spec.x1 = 2.0 * t.gamma_fit * depth / std::tan(w.beta_right);
    spec.z0 = w.water_level - 3.0 * depth;
    spec.z1 = w.water_level + 1.5 * depth;
    spec.mirror_x = w.half;
    spec.width_px = 1000;
    spec.height_px = 560;
    spec.title = run_name(r.peaks[i].source) + ": p and the free surface at the a#dz#u peak, t = " +
                 num(1e3 * r.peaks[i].raw.t_star, "%.4g") + " ms after contact";
    const std::string name = "peak_field_" + run_name(r.peaks[i].source) + ".png";
    write_field_png(snapshot, spec, at(name));
    r.files.push_back(at(name));
  }

  if (r.pile_up.present) {
    const PileUpStudy& p = r.pile_up;
    std::vector<std::string> labels;
    for (std::size_t i : p.runs)
      labels.push_back("#gb#dL#u = " + num(rad_to_deg(r.wedges[i]->beta_left), "%.3g") + ", #gb#dR#u = " +
                       num(rad_to_deg(r.wedges[i]->beta_right), "%.3g") + " deg");
    PlotSpec f12 = az_histories(r, p.runs, "Fig. 12: a#dz#u(t) of the wedges, raw (thin) and " + span, labels);
    save(f12, "fig12_az_history.png");

    std::vector<double> tb, gb, beta_deg, az, az_th, kap, ts, ts_th, zs, zs_th, sym_beta, sym_gamma;
    for (std::size_t i : p.runs) {
      const RunTheory& t = *r.theory[i];
      const PeakState& s = chosen(r, i);
      tb.push_back(std::tan(t.beta_bar));
      gb.push_back(t.gamma_bar);
      beta_deg.push_back(rad_to_deg(t.beta_bar));
      az.push_back(s.a_zmax);
      az_th.push_back(t.a_zmax);
      kap.push_back(s.kappa);
      ts.push_back(1e3 * s.t_star);  // ms and mm, as in Fig. 4
      ts_th.push_back(1e3 * t.t_star);
      zs.push_back(1e3 * s.z_star);
      zs_th.push_back(1e3 * t.z_star);
      if (std::abs(r.wedges[i]->beta_left - r.wedges[i]->beta_right) < 1e-9) {
        sym_beta.push_back(rad_to_deg(t.beta_bar));
        sym_gamma.push_back(t.gamma_bar);
      }
    }
    const double pad_t = 0.1 * (p.tan_hi - p.tan_lo);
    {
      // Fig. 14a: the paper draws Dobrovol'skaya's gamma(beta); here the symmetric runs' eq (16)
      // beside Wagner's pi/2 and the paper's fit, over the angles run.
      PlotSpec spec;
      spec.title = "Fig. 14a: #gg of the symmetric wedges (eq (16) with #gb#dL#u = #gb#dR#u)";
      spec.x_label = "#gb [deg]";
      spec.y_label = "#gg [-]";
      spec.y_headroom = 0.5;
      const double lo = beta_deg.front() - 2, hi = beta_deg.back() + 2;
      if (!sym_beta.empty()) spec.series.push_back(scatter(sym_beta, sym_gamma, "runs", 0));
      spec.series.push_back(styled(curve(lo, hi, [](double) { return wagner_pile_up; }), "Wagner: #gp/2", 2,
                                   PlotSeries::Style::dashed));
      spec.series.push_back(styled(curve(lo, hi, [](double b) { return paper_pile_up_fit(deg_to_rad(b)); }),
                                   "the paper's fit, Fig. 14b", 1));
      save(spec, "fig14a_gamma_vs_beta.png");
    }
    {
      PlotSpec spec;
      spec.title = "Fig. 14b: #gg#davg#u against tan #gb#davg#u (eq (16) per run)";
      spec.x_label = "tan #gb#davg#u [-]";
      spec.y_label = "#gg#davg#u [-]";
      spec.y_headroom = 0.5;
      spec.series.push_back(scatter(tb, gb, "runs" + peaks_of, 0));
      spec.series.push_back(styled(curve(p.tan_lo - pad_t, p.tan_hi + pad_t, [&](double x) { return p.fit(x); }),
                                   "fit " + num(p.fit.slope, "%.4f") + " tan #gb#davg#u " + (p.fit.intercept < 0 ? "- " : "+ ") +
                                       num(std::abs(p.fit.intercept), "%.4f"),
                                   0));
      spec.series.push_back(styled(curve(p.tan_lo - pad_t, p.tan_hi + pad_t,
                                         [](double x) { return paper_pile_up_fit_slope * x + paper_pile_up_fit_intercept; }),
                                   "the paper: -0.3245 tan #gb#davg#u + 1.3841", 1, PlotSeries::Style::dashed));
      save(spec, "fig14b_gamma_bar_vs_tan_beta_bar.png");
    }
    auto fig15 = [&](const char* name, const std::string& title, const std::string& y_label, const std::vector<double>& y,
                     const std::vector<double>* theory, const std::string& theory_label, double constant,
                     const std::vector<std::size_t>* band_of = nullptr) {
      PlotSpec spec;
      spec.title = title;
      spec.x_label = "#gb#davg#u [deg]";
      spec.y_label = y_label;
      spec.y_headroom = 0.5;
      spec.series.push_back(scatter(beta_deg, y, "runs" + peaks_of, 0));
      if (band_of) spec.series.back() = with_band(spec.series.back(), r, *band_of);
      if (theory)
        spec.series.push_back(styled(scatter(beta_deg, *theory, "", 1), theory_label, 1, PlotSeries::Style::dashed));
      else
        spec.series.push_back(styled(curve(beta_deg.front() - 1, beta_deg.back() + 1, [&](double) { return constant; }),
                                     theory_label, 1, PlotSeries::Style::dashed));
      save(spec, name);
    };
    fig15("fig15a_azmax_vs_beta_bar.png", "Fig. 15a: a#dz,max#u against #gb#davg#u", "a#dz,max#u [m/s#u2#d]", az, &az_th,
          "eq (17a), the paper's #gg#davg#u fit", 0);
    fig15("fig15b_kappa_vs_beta_bar.png", "Fig. 15b: #gk against #gb#davg#u" + band_note(r), "#gk [-]", kap,
          nullptr, "5/6", velocity_ratio_at_peak, &p.runs);
    fig15("fig15c_tstar_vs_beta_bar.png", "Fig. 15c: t* against #gb#davg#u", "t* [ms]", ts, &ts_th, "eq (17d)", 0);
    fig15("fig15d_zstar_vs_beta_bar.png", "Fig. 15d: z* against #gb#davg#u", "z* [mm]", zs, &zs_th, "eq (17b)", 0);
  }
}

void run_analyze(const AnalyzeOptions& options, std::ostream& out, std::ostream& err) {
  AnalyzeReport report = analyze_runs(options);
  for (const auto& w : report.warnings) err << "plunge analyze: warning: " << w << "\n";
  out << format_report(report);
  write_report_files(report);
  out << "\nwrote";
  for (const auto& f : report.files) out << " " << f;
  out << "\n";
}

}  // namespace plunge::analysis
