// Subcommands of the plunge program; each registers itself on the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace plunge::cli {
void register_run(CLI::App& app);
void register_theory(CLI::App& app);
void register_analyze(CLI::App& app);
void register_sweep(CLI::App& app);
}  // namespace plunge::cli
