// `plunge theory`: the closed-form momentum theory of wedge entry, eq (1) of the paper for a
// symmetric wedge and eq (15)-(17) for an asymmetric one. Parsing and printing only; the
// formulas are in analysis/theory.hpp.
#include "cases/commands.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "analysis/logvinovich.hpp"
#include "analysis/theory.hpp"

namespace plunge::cli {

namespace {

// `--model logvinovich`: the peak of the modified Logvinovich model's free fall.
void print_logvinovich(const analysis::TheoryInput& in, bool has_pile_up, bool json) {
  if (in.asymmetric)
    throw std::runtime_error("theory: --model logvinovich is for a symmetric wedge: give --deadrise DEG");
  if (has_pile_up)
    throw std::runtime_error("theory: --model logvinovich takes no --pile-up: the model wets Wagner's width");
  analysis::require_wedge_input(in);
  const analysis::LogvinovichPeak p =
      analysis::logvinovich_peak(analysis::deg_to_rad(in.deadrise_deg), in.mass, in.v0, in.rho);
  const struct {
    const char* name;
    double value;
    const char* unit;
  } e[] = {{"beta", in.deadrise_deg, "deg"}, {"mass", in.mass, "kg/m"},      {"v0", in.v0, "m/s"},
           {"rho", in.rho, "kg/m^3"},        {"a_zmax", p.a_zmax, "m/s^2"},  {"z_star", p.z_star, "m"},
           {"vz_star", p.vz_star, "m/s"},    {"kappa", p.vz_star / in.v0, "-"}, {"t_star", p.t_star, "s"}};
  char buf[96];
  if (json) {
    std::cout << "{\"model\": \"logvinovich\"";
    for (const auto& x : e) {
      std::snprintf(buf, sizeof buf, ", \"%s\": %.12g", x.name, x.value);
      std::cout << buf;
    }
    std::cout << "}\n";
    return;
  }
  std::cout << "model = logvinovich\n";
  for (const auto& x : e) {
    std::snprintf(buf, sizeof buf, "%s = %.6g %s\n", x.name, x.value, x.unit);
    std::cout << buf;
  }
}

}  // namespace

void register_theory(CLI::App& app) {
  struct Options {
    double deadrise = 0.0, left = 0.0, right = 0.0, mass = 0.0, v0 = 0.0, pile_up = 0.0;
    double rho = analysis::default_water_density;
    bool json = false;
    std::string model = "momentum";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "theory",
      "Peak impact of a wedge from von Karman's momentum theory (docs/analysis.md):\n"
      "a_zmax, z_star, vz_star, t_star at the acceleration peak, and the shape factor S_T.\n"
      "  plunge theory --deadrise 30 --mass 4.6842 --v0 5.5 [--pile-up 1.1967]\n"
      "  plunge theory --deadrise-left 20 --deadrise-right 40 --mass 4.6842 --v0 5.5\n"
      "Without --pile-up, gamma comes from the paper's fit -0.3245 tan(beta_bar) + 1.3841,\n"
      "meant for beta_bar in [10, 30] deg: outside it, give --pile-up.\n"
      "--model logvinovich integrates the free fall of a symmetric wedge with Korobkin's modified\n"
      "Logvinovich model instead (gravity off; no pile-up coefficient: Wagner's wetted width).");
  CLI::Option* o_deadrise = sub->add_option("--deadrise", opt->deadrise, "deadrise angle of a symmetric wedge [deg]");
  CLI::Option* o_left = sub->add_option("--deadrise-left", opt->left, "left deadrise angle of an asymmetric wedge [deg]");
  CLI::Option* o_right = sub->add_option("--deadrise-right", opt->right, "right deadrise angle of an asymmetric wedge [deg]");
  sub->add_option("--mass", opt->mass, "body mass per metre of span [kg/m]")->required();
  sub->add_option("--v0", opt->v0, "downward velocity at first water contact [m/s]")->required();
  CLI::Option* o_pile_up = sub->add_option("--pile-up", opt->pile_up, "pile-up coefficient gamma [-] (Wagner: pi/2)");
  sub->add_option("--rho", opt->rho, "water density [kg/m^3]")->capture_default_str();
  sub->add_option("--model", opt->model,
                  "momentum: von Karman's theory, eq (1) or (17); logvinovich: the modified Logvinovich model's free fall "
                  "(symmetric wedge; docs/analysis.md)")
      ->check(CLI::IsMember({"momentum", "logvinovich"}))
      ->capture_default_str();
  sub->add_flag("--json", opt->json, "print one JSON object instead of name = value unit lines");

  sub->callback([opt, o_deadrise, o_left, o_right, o_pile_up]() {
    const bool sym = o_deadrise->count() > 0;
    const bool has_left = o_left->count() > 0;
    const bool has_right = o_right->count() > 0;
    if (sym && (has_left || has_right)) {
      throw std::runtime_error(
          "theory: give either --deadrise DEG (symmetric wedge) or both --deadrise-left DEG and "
          "--deadrise-right DEG (asymmetric wedge), not both forms");
    }
    if (!sym && !(has_left && has_right)) {
      throw std::runtime_error(
          has_left || has_right
              ? "theory: an asymmetric wedge needs both --deadrise-left and --deadrise-right"
              : "theory: no deadrise angle: give --deadrise DEG, or --deadrise-left DEG and --deadrise-right DEG");
    }
    analysis::TheoryInput in;
    in.asymmetric = !sym;
    in.deadrise_deg = opt->deadrise;
    in.deadrise_left_deg = opt->left;
    in.deadrise_right_deg = opt->right;
    in.mass = opt->mass;
    in.v0 = opt->v0;
    in.has_pile_up = o_pile_up->count() > 0;
    in.pile_up = opt->pile_up;
    in.rho = opt->rho;
    if (opt->model == "logvinovich") {
      print_logvinovich(in, o_pile_up->count() > 0, opt->json);
      return;
    }
    const analysis::TheoryResult r = analysis::evaluate_theory(in);
    if (!r.warning.empty()) std::cerr << "plunge theory: warning: " << r.warning << "\n";
    std::cout << (opt->json ? analysis::format_theory_json(r) : analysis::format_theory_text(r));
  });
}

}  // namespace plunge::cli
