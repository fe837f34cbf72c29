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
// Runs `c` into `dir` (a restart from dir's checkpoint with `restart`), or only checks it. Both
// make the same checks before anything is allocated or written: the case (already parsed), the
// grid, the memory estimate against this machine's, and the body in the grid (--check on the
// geometry fields alone, a run on its own fields before it makes its folder).
void run_case(const solver::Case& c, const std::string& dir, bool check_only, bool restart, bool force) {
  Kokkos::ScopeGuard kokkos;
  const solver::MemoryEstimate m = solver::estimate_memory(c);
  const double physical = solver::physical_memory_bytes();
  const bool too_big = physical > 0 && m.bytes > physical;
  const std::string memory = "about " + solver::format_bytes(m.bytes) + " (" + std::to_string(static_cast<long long>(m.padded_cells)) +
                             " cells with ghosts x " + std::to_string(static_cast<int>(m.doubles_per_cell + 0.5)) +
                             " doubles: " + m.breakdown + ")";
  const std::string machine = physical > 0 ? solver::format_bytes(physical) : "unknown";
  if (check_only) {
    const solver::CaseCheck check = solver::Simulation::check(c);
    std::cout << c.source << ": ok: case " << c.name << ", grid " << m.cells[0] << " x " << m.cells[1] << " x "
              << m.cells[2] << ", output would go to " << dir << "\n"
              << "  memory: " << memory << "; this machine has " << machine
              << (too_big ? ": `plunge run` refuses it without --force" : "") << "\n";
    if (!check.body.empty()) std::cout << "  body " << check.body << "\n";
    return;
  }
  if (too_big && !force)
    throw std::runtime_error(c.source + ": the run needs " + memory + ", more than this machine's " + machine +
                             " of memory: give larger spacings, or --force to run anyway");
  solver::Simulation sim(c);  // allocates the fields; the body's checks come before any output
  sim.run(dir, std::cout, {}, restart);
}
}  // namespace

void register_run(CLI::App& app) {
  struct Options {
    std::string case_file;
    std::string output_dir;
    bool check_only = false;
    bool restart = false;
    bool force = false;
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
  run->add_flag("--check", opt->check_only,
                "make every check a run makes (case, grid, body, probes) without allocating the flow fields;\n"
                "print a summary and the memory a run would take; write nothing");
  run->add_flag("--force", opt->force, "run even when the memory estimate exceeds this machine's physical memory");
  run->add_flag("--restart", opt->restart,
                "go on from the output folder's checkpoint.h5 (the same case; only [time] end and max_steps\n"
                "and [output] may change)");
  run->callback([opt, run]() {
    if (run->count("case") > 0 && opt->case_file.empty())
      throw std::runtime_error("the case file name is empty (leave CASE out for the built-in default case)");
    if (run->count("--output") > 0 && opt->output_dir.empty())
      throw std::runtime_error("the output folder (-o) is empty (leave -o out for the case's [output] dir)");
    const solver::Case c = opt->case_file.empty()
                               ? solver::parse_case(default_case_text, default_case_name)
                               : solver::load_case(opt->case_file);
    run_case(c, opt->output_dir.empty() ? c.output.dir : opt->output_dir, opt->check_only, opt->restart, opt->force);
  });

  CLI::App* resume = app.add_subcommand(
      "resume",
      "Go on with a run from RUN_DIR/checkpoint.h5, with the case it was started with (kept in the\n"
      "checkpoint); the output continues in RUN_DIR. `plunge run CASE --restart` does the same with a\n"
      "case file, whose end time and [output] may differ.");
  resume->add_option("run_dir", opt->resume_dir, "the run's output folder")->required();
  resume->add_flag("--force", opt->force, "run even when the memory estimate exceeds this machine's physical memory");
  resume->callback([opt]() {
    if (opt->resume_dir.empty()) throw std::runtime_error("the run folder is empty (give the folder a run wrote)");
    const std::string path = opt->resume_dir + "/checkpoint.h5";
    const solver::Case c = solver::parse_case(solver::checkpoint_case_text(path), path + " (its case)");
    run_case(c, opt->resume_dir, false, true, opt->force);
  });
}

}  // namespace plunge::cli
