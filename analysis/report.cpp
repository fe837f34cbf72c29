// `plunge analyze` (see report.hpp).
#include "analysis/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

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
  AnalyzeReport report;
  report.options = options;
  std::vector<RunPeak> points;
  for (const auto& run : options.runs) {
    const RunHistory h = read_history(run);
    PeakResult p = extract_peaks(h, options.peaks);
    for (const auto& w : p.warnings) report.warnings.push_back(w);
    const PeakState& s = options.fit_raw_peaks ? p.raw : p.smoothed;
    points.push_back({p.contact.v_z0, s.a_zmax, s.t_star, s.z_star, s.vz_star, s.kappa, s.a_xmax});
    report.peaks.push_back(std::move(p));
  }
  if (points.size() < 2) {
    throw std::runtime_error("analyze: 1 run given; the fits against v0 need at least 2 runs "
                             "with different v_z0 (the paper uses 4)");
  }
  if (points.size() == 2) {
    report.warnings.push_back("2 runs: each straight-line fit passes through both, so R^2 = 1 "
                              "and RMSE = 0 say nothing");
  }
  report.fits = fit_series(points, options.rho);
  return report;
}

std::string format_report(const AnalyzeReport& r) {
  std::ostringstream os;
  const char* which = r.options.fit_raw_peaks ? "raw" : "smoothed";
  const auto& sm = r.options.peaks.smoothing;
  os << "peaks (" << which << " signal; LOWESS span " << num(sm.span) << ", " << sm.iterations
     << " robustness iterations; t, z from first contact):\n";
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
  const SeriesFits& f = r.fits;
  os << "\nfits (least squares with intercept):\n";
  os << fit_line("a_zmax", "v0^2", f.az_vs_v0sq, "m/s^2");
  os << fit_line("t_star", "/v0", f.tstar_vs_inv_v0, "s");
  os << fit_line("vz_star", "v0", f.vzstar_vs_v0, "m/s");
  if (f.has_axmax) os << fit_line("a_xmax", "v0", f.axmax_vs_v0, "m/s^2");
  os << "\nshape factor from the a_zmax slope (rho = " << num(f.rho) << " kg/m^3):\n";
  os << "  S_T = " << num(f.shape_factor_st, "%.5g") << " kg/m      (the paper's Table 2 form, M tan^2(beta)/gamma^2)\n";
  os << "  S   = " << num(f.shape_factor_s, "%.5g") << " (kg/m)^-1/2  (eq (2)-(4) form, 1/sqrt(S_T))\n";
  os << "\ntheory from S_T against the runs:\n";
  auto theory_line = [&](const std::string& lhs, const std::string& rmse_name, double rmse_value,
                         const char* unit) {
    os << "  " << pad(lhs, 34) << "RMSE of " << pad(rmse_name, 8) << "= " << num(rmse_value, "%.4g")
       << (*unit ? " " : "") << unit << "\n";
  };
  theory_line("z_star_theory  = " + num(f.z_star_theory, "%.5g") + " m", "z_star", f.rmse_z_star, "m");
  theory_line("t_star_theory  = " + num(16.0 / 15.0 * f.z_star_theory, "%.5g") + "/v0 s", "t_star",
              f.rmse_t_star, "s");
  theory_line("vz_star_theory = 5/6 v0 m/s", "vz_star", f.rmse_vz_star, "m/s");
  theory_line("kappa_theory   = 5/6", "kappa", f.rmse_kappa, "");
  return os.str();
}

void write_report_files(AnalyzeReport& r) {
  const std::string dir = r.options.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot create the output directory");
  auto at = [&](const char* name) { return (fs::path(dir) / name).string(); };

  {
    std::ostringstream os;
    os << "run,source,t_contact[s],v_z0[m/s]";
    for (const char* k : {"raw", "smoothed"}) {
      for (const char* q : {"a_zmax[m/s2]", "t_star[s]", "z_star[m]", "vz_star[m/s]", "kappa[-]",
                            "theta_star[deg]", "vx_star[m/s]", "a_xmax[m/s2]", "delay[s]"}) {
        os << "," << k << "_" << q;
      }
    }
    os << "\n";
    for (const auto& p : r.peaks) {
      os << run_name(p.source) << "," << p.source << "," << num(p.contact.t, "%.10g") << ","
         << num(p.contact.v_z0, "%.10g");
      for (const PeakState* s : {&p.raw, &p.smoothed}) {
        for (double v : {s->a_zmax, s->t_star, s->z_star, s->vz_star, s->kappa, s->theta, s->vx,
                         s->a_xmax, s->delay}) {
          os << "," << num(v, "%.10g");
        }
      }
      os << "\n";
    }
    write_text(at("peaks.csv"), os.str(), r.files);
  }
  const SeriesFits& f = r.fits;
  {
    std::ostringstream os;
    os << "fit,slope,intercept,r2,rmse,n\n";
    auto row = [&](const char* name, const LinearFit& lf) {
      os << name << "," << num(lf.slope, "%.10g") << "," << num(lf.intercept, "%.10g") << ","
         << num(lf.r2, "%.10g") << "," << num(lf.rmse, "%.10g") << "," << lf.n << "\n";
    };
    row("a_zmax_vs_v0sq", f.az_vs_v0sq);
    row("t_star_vs_inv_v0", f.tstar_vs_inv_v0);
    row("vz_star_vs_v0", f.vzstar_vs_v0);
    if (f.has_axmax) row("a_xmax_vs_v0", f.axmax_vs_v0);
    write_text(at("fits.csv"), os.str(), r.files);
  }
  {
    std::ostringstream os;
    os << "name,value,unit\n"
       << "rho," << num(f.rho, "%.10g") << ",kg/m^3\n"
       << "shape_factor_ST," << num(f.shape_factor_st, "%.10g") << ",kg/m\n"
       << "shape_factor_S," << num(f.shape_factor_s, "%.10g") << ",(kg/m)^-1/2\n"
       << "z_star_theory," << num(f.z_star_theory, "%.10g") << ",m\n"
       << "rmse_z_star," << num(f.rmse_z_star, "%.10g") << ",m\n"
       << "rmse_t_star," << num(f.rmse_t_star, "%.10g") << ",s\n"
       << "rmse_vz_star," << num(f.rmse_vz_star, "%.10g") << ",m/s\n"
       << "rmse_kappa," << num(f.rmse_kappa, "%.10g") << ",-\n";
    write_text(at("summary.csv"), os.str(), r.files);
  }
  {
    std::ostringstream os;
    os << "run,v_z0[m/s],z_star[m],z_star_theory[m],t_star[s],t_star_theory[s],vz_star[m/s],"
          "vz_star_theory[m/s],kappa[-],kappa_theory[-]\n";
    for (std::size_t i = 0; i < r.peaks.size(); ++i) {
      const auto& s = chosen(r, i);
      os << run_name(r.peaks[i].source) << "," << num(r.peaks[i].contact.v_z0, "%.10g") << ","
         << num(s.z_star, "%.10g") << "," << num(f.z_star_theory, "%.10g") << ","
         << num(s.t_star, "%.10g") << "," << num(f.t_star_theory[i], "%.10g") << ","
         << num(s.vz_star, "%.10g") << "," << num(f.vz_star_theory[i], "%.10g") << ","
         << num(s.kappa, "%.10g") << "," << num(velocity_ratio_at_peak, "%.10g") << "\n";
    }
    write_text(at("theory.csv"), os.str(), r.files);
  }
  if (!r.options.plots) return;

  // Runs sorted by v0 give lines through the points in order.
  const std::size_t n = r.peaks.size();
  std::vector<double> v0(n), v0sq(n), inv_v0(n), az(n), ts(n), zs(n), vs(n), kap(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = chosen(r, i);
    v0[i] = r.peaks[i].contact.v_z0;
    v0sq[i] = v0[i] * v0[i];
    inv_v0[i] = 1.0 / v0[i];
    az[i] = s.a_zmax;
    ts[i] = s.t_star;
    zs[i] = s.z_star;
    vs[i] = s.vz_star;
    kap[i] = s.kappa;
  }
  double vmin = v0[0], vmax = v0[0];
  for (double v : v0) {
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  auto curve = [&](double a, double b, auto&& fn) {
    PlotSeries s;
    for (int k = 0; k <= 100; ++k) {
      const double x = a + (b - a) * k / 100.0;
      s.x.push_back(x);
      s.y.push_back(fn(x));
    }
    return s;
  };
  const std::string data_label = r.options.fit_raw_peaks ? "runs (raw peaks)" : "runs (smoothed peaks)";
  auto points = [&](const std::vector<double>& x, const std::vector<double>& y) {
    PlotSeries s;
    s.x = x;
    s.y = y;
    s.style = PlotSeries::Style::points;
    s.label = data_label;
    s.color = 0;
    return s;
  };
  auto save = [&](PlotSpec& spec, const char* name) {
    write_png_plot(spec, at(name));
    r.files.push_back(at(name));
  };

  {
    PlotSpec spec;
    spec.title = "a#dz#u(t): raw (thin) and LOWESS span " + num(r.options.peaks.smoothing.span);
    spec.x_label = "t from first contact [s]";
    spec.y_label = "a#dz#u [m/s#u2#d]";
    for (std::size_t i = 0; i < n; ++i) {
      PlotSeries raw;
      raw.x = r.peaks[i].t_from_contact;
      raw.y = r.peaks[i].az;
      raw.width = 0.6;
      raw.color = static_cast<int>(i);
      PlotSeries smooth;
      smooth.x = r.peaks[i].t_from_contact;
      smooth.y = r.peaks[i].az_smoothed;
      smooth.color = static_cast<int>(i);
      smooth.label = run_name(r.peaks[i].source) + ", v#dz0#u = " + num(v0[i], "%.3g") + " m/s";
      spec.series.push_back(std::move(raw));
      spec.series.push_back(std::move(smooth));
    }
    save(spec, "az_history.png");
  }
  {
    PlotSpec spec;
    spec.title = "a#dz,max#u vs v#dz0#u#u2#d: S#dT#u = " + num(f.shape_factor_st, "%.5g") + " kg/m";
    spec.x_label = "v#dz0#u#u2#d [m#u2#d/s#u2#d]";
    spec.y_label = "a#dz,max#u [m/s#u2#d]";
    spec.legend = PlotSpec::Legend::top_left;
    spec.series.push_back(points(v0sq, az));
    PlotSeries fit = curve(0.0, vmax * vmax * 1.05, [&](double x) { return f.az_vs_v0sq(x); });
    fit.label = "fit " + num(f.az_vs_v0sq.slope, "%.5g") + " v#dz0#u#u2#d " +
                (f.az_vs_v0sq.intercept < 0 ? "- " : "+ ") + num(std::abs(f.az_vs_v0sq.intercept), "%.4g");
    fit.color = 1;
    spec.series.push_back(std::move(fit));
    save(spec, "azmax_vs_v0sq.png");
  }
  {
    PlotSpec spec;
    spec.title = "t* vs 1/v#dz0#u";
    spec.x_label = "1/v#dz0#u [s/m]";
    spec.y_label = "t* [s]";
    spec.legend = PlotSpec::Legend::top_left;
    spec.series.push_back(points(inv_v0, ts));
    PlotSeries th = curve(0.0, 1.05 / vmin, [&](double x) { return 16.0 / 15.0 * f.z_star_theory * x; });
    th.label = "theory eq (4): " + num(16.0 / 15.0 * f.z_star_theory, "%.4g") + "/v#dz0#u";
    th.color = 1;
    PlotSeries fit = curve(0.0, 1.05 / vmin, [&](double x) { return f.tstar_vs_inv_v0(x); });
    fit.label = "fit";
    fit.style = PlotSeries::Style::dashed;
    fit.color = 2;
    spec.series.push_back(std::move(th));
    spec.series.push_back(std::move(fit));
    save(spec, "tstar_vs_inv_v0.png");
  }
  {
    PlotSpec spec;
    spec.title = "z* vs v#dz0#u";
    spec.x_label = "v#dz0#u [m/s]";
    spec.y_label = "z* [m]";
    spec.y_headroom = 0.35;
    spec.series.push_back(points(v0, zs));
    PlotSeries th = curve(0.0, 1.05 * vmax, [&](double) { return f.z_star_theory; });
    th.label = "theory eq (3): " + num(f.z_star_theory, "%.4g") + " m";
    th.color = 1;
    spec.series.push_back(std::move(th));
    save(spec, "zstar_vs_v0.png");
  }
  {
    PlotSpec spec;
    spec.title = "v#dz#u* vs v#dz0#u";
    spec.x_label = "v#dz0#u [m/s]";
    spec.y_label = "v#dz#u* [m/s]";
    spec.legend = PlotSpec::Legend::top_left;
    spec.series.push_back(points(v0, vs));
    PlotSeries th = curve(0.0, 1.05 * vmax, [&](double x) { return velocity_ratio_at_peak * x; });
    th.label = "theory eq (1c): 5/6 v#dz0#u";
    th.color = 1;
    spec.series.push_back(std::move(th));
    save(spec, "vzstar_vs_v0.png");
  }
  {
    PlotSpec spec;
    spec.title = "#gk = v#dz#u*/v#dz0#u vs v#dz0#u";
    spec.x_label = "v#dz0#u [m/s]";
    spec.y_label = "#gk [-]";
    spec.y_headroom = 0.35;
    spec.series.push_back(points(v0, kap));
    PlotSeries th = curve(0.0, 1.05 * vmax, [&](double) { return velocity_ratio_at_peak; });
    th.label = "theory 5/6";
    th.color = 1;
    spec.series.push_back(std::move(th));
    save(spec, "kappa_vs_v0.png");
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
