// `plunge sweep CASE --vary KEY=V1,V2,... [-o DIR] [--jobs N]`: a case over the product of value
// lists (solver/sweep.hpp, docs/sweeps.md).
#include "cases/commands.hpp"
#include "solver/case.hpp"
#include "solver/sweep.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace plunge::cli {

void register_sweep(CLI::App& app) {
  struct Options {
    std::string case_file;
    std::vector<std::string> vary;
    std::string output_dir;
    int jobs = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run CASE over the product of value lists (docs/sweeps.md), each point in its own folder of DIR\n"
      "(default sweeps/<case name>/) named by its values, with a manifest (DIR/sweep.toml). The same\n"
      "command again skips the finished points and restarts an interrupted one from its checkpoint.\n"
      "  plunge sweep cases/wedge_drop_half.toml --vary motion.v0=2,4,6\n"
      "  plunge sweep CASE --vary body.beta_left_deg=10,15 --vary body.beta_right_deg=30,25 --jobs 2");
  sweep->add_option("case", opt->case_file, "TOML case file (docs/case_schema.md)")->required();
  sweep->add_option("--vary", opt->vary,
                    "KEY=V1,V2,...: a case key as written in the case file (table.key) and its values;\n"
                    "repeat for more keys (the points are the product, the first key slowest)")
      ->required();
  sweep->add_option("-o,--output", opt->output_dir, "the sweep's folder (default sweeps/<case name>)");
  sweep->add_option("--jobs", opt->jobs, "points run side by side, the threads divided among them (default 1)");
  sweep->callback([opt]() {
    solver::SweepOptions o;
    o.case_file = opt->case_file;
    for (const auto& v : opt->vary) o.axes.push_back(solver::parse_vary(v));
    o.jobs = opt->jobs;
    if (opt->output_dir.empty()) {
      const solver::Case c = solver::load_case(opt->case_file);
      o.dir = (std::filesystem::path("sweeps") / c.name).string();
    } else {
      o.dir = opt->output_dir;
    }
    const int failed = solver::run_sweep(o, std::cout);
    if (failed > 0)
      throw std::runtime_error(std::to_string(failed) + " sweep point" + (failed > 1 ? "s" : "") +
                               " failed (listed above; their logs are in their folders)");
  });
}

}  // namespace plunge::cli
