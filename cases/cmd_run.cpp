// `plunge run [CASE]`: one simulation. The case is read and checked in full before anything is
// written, so a bad case file leaves no output behind.
#include "cases/commands.hpp"
#include "default_case.hpp"
#include "solver/case.hpp"
#include "solver/simulation.hpp"

#include <Kokkos_Core.hpp>

#include <iostream>
#include <memory>
#include <stdexcept>

namespace plunge::cli {

namespace {
// Runs `c` into `dir` (a restart from dir's checkpoint with `restart`), or only checks it.
void run_case(const solver::Case& c, const std::string& dir, bool check_only, bool restart) {
  Kokkos::ScopeGuard kokkos;
  solver::Simulation sim(c);  // builds the grid: its errors come before any output
  if (check_only) {
    std::cout << c.source << ": ok: case " << c.name << ", grid " << sim.grid().cells(0) << " x "
              << sim.grid().cells(1) << " x " << sim.grid().cells(2) << ", output would go to " << dir << "\n";
    return;
  }
  sim.run(dir, std::cout, {}, restart);
}
}  // namespace

void register_run(CLI::App& app) {
  struct Options {
    std::string case_file;
    std::string output_dir;
    bool check_only = false;
    bool restart = false;
    std::string resume_dir;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Run one simulation. Without CASE, runs the built-in default case (a copy of cases/default.toml).\n"
      "Output goes to [output] dir of the case (default runs/<case name>/): fields/*.h5 with fields.xmf\n"
      "and fields_inertial.xmf for ParaView, history.csv and history.h5, checkpoint.h5.\n"
      "Case file schema (keys, units, defaults): docs/case_schema.md.");
  run->add_option("case", opt->case_file, "TOML case file (see docs/case_schema.md)");
  run->add_option("-o,--output", opt->output_dir, "output folder (overrides [output] dir)");
  run->add_flag("--check", opt->check_only, "read and check the case file, print a summary, write nothing");
  run->add_flag("--restart", opt->restart,
                "go on from the output folder's checkpoint.h5 (the same case; only [time] end and max_steps\n"
                "and [output] may change)");
  run->callback([opt, run]() {
    if (run->count("case") > 0 && opt->case_file.empty())
      throw std::runtime_error("the case file name is empty (leave CASE out for the built-in default case)");
    const solver::Case c = opt->case_file.empty()
                               ? solver::parse_case(default_case_text, default_case_name)
                               : solver::load_case(opt->case_file);
    run_case(c, opt->output_dir.empty() ? c.output.dir : opt->output_dir, opt->check_only, opt->restart);
  });

  CLI::App* resume = app.add_subcommand(
      "resume",
      "Go on with a run from RUN_DIR/checkpoint.h5, with the case it was started with (kept in the\n"
      "checkpoint); the output continues in RUN_DIR. `plunge run CASE --restart` does the same with a\n"
      "case file, whose end time and [output] may differ.");
  resume->add_option("run_dir", opt->resume_dir, "the run's output folder")->required();
  resume->callback([opt]() {
    const std::string path = opt->resume_dir + "/checkpoint.h5";
    const solver::Case c = solver::parse_case(solver::checkpoint_case_text(path), path + " (its case)");
    run_case(c, opt->resume_dir, false, true);
  });
}

}  // namespace plunge::cli
