// The plunge program: run a case, print closed-form theory, analyse run histories.
#include "cases/commands.hpp"
#include "solver/printable.hpp"

#include <exception>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{
      "plunge: bodies hitting water (wedge entry, helicopter ditching) and their impact loads.\n"
      "Case files are TOML; their schema is docs/case_schema.md. Examples:\n"
      "  plunge run                       run the built-in default case (cases/default.toml)\n"
      "  plunge run cases/dam_break.toml  run a case file; output in runs/<name>/\n"
      "  plunge theory --deadrise 30 --mass 4.6842 --v0 5.5\n"
      "  plunge sweep cases/wedge_drop_half.toml --vary motion.velocity=[0,0,-4],[0,0,-5.5]\n"
      "  plunge analyze runs/wedge-*"};
  app.require_subcommand(1);
  plunge::cli::register_run(app);
  plunge::cli::register_theory(app);
  plunge::cli::register_analyze(app);
  plunge::cli::register_sweep(app);
  // A first word that is no command would reach CLI11 as a stray argument, which answers "A
  // subcommand is required" as if none had been given: name the word and the commands instead.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    const CLI::App& commands = app;  // the const overload: every subcommand, none filtered out
    for (const CLI::App* sub : commands.get_subcommands(std::function<bool(const CLI::App*)>())) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == word;
    }
    if (!known) {
      std::cerr << "plunge: error: unknown command '" << plunge::printable(word) << "' (the commands are " << names
                << "; plunge --help)\n";
      return 1;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "plunge: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
