#pragma once
// The CLI's subcommands. Each is thin: parse, build a Case, call the library, print.
#include <string>

#include <CLI/CLI.hpp>

namespace dedstream::app {

// Registers the subcommand on `app`; the callback runs it. Returns the exit code
// through `exit_code`. An option's description quotes a key's allowed values as
// "<allowed:KEY>", filled in when help is printed (main.cpp's formatter).
void add_run_command(CLI::App& app, int& exit_code);
void add_collide_command(CLI::App& app, int& exit_code);
void add_keys_command(CLI::App& app, int& exit_code);
void add_measures_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_reproduce_command(CLI::App& app, int& exit_code);
void add_plot_command(CLI::App& app, int& exit_code);
void add_calibrate_command(CLI::App& app, int& exit_code);

// Draws figures of a finished run directory into it (the Python layer, as
// `dedstream plot` does; `figures` a comma-separated list of its names);
// returns its exit status (non-zero: not drawn, e.g. no python3 or matplotlib).
int draw_run_figures(const std::string& run_dir, const std::string& figures);

}  // namespace dedstream::app
