#pragma once
// The subcommands of pta-harness; each adds itself to the CLI11 app and runs when chosen.

#include "common/program.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace pta::harness {

void add_simulate_command(CLI::App& app);
void add_map_commands(CLI::App& app); // sample-map and fit-maps
void add_run_command(CLI::App& app);
void add_nightly_command(CLI::App& app);
void add_qualify_command(CLI::App& app);
void add_diagnose_command(CLI::App& app);
void add_replay_command(CLI::App& app); // a recorded log against a controller build
void add_compensate_command(CLI::App& app);
void add_compare_command(CLI::App& app); // two runs, nightlies or builds side by side
void add_schema_command(CLI::App& app);  // summary.json's JSON Schema

/// The running pta-harness executable's path (/proc/self/exe): pta-emulator and pta-controller are beside it.
[[nodiscard]] std::string own_executable();

} // namespace pta::harness
