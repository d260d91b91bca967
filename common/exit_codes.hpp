#pragma once
// The exit codes of every program of the project (docs/bad-input.md): 0 pass, 1 a check failed, 2 usage, bad input
// or set-up (nothing was judged), 130 interrupted (SIGINT or SIGTERM, as a shell reports 128 + SIGINT).

#include <CLI/CLI.hpp>

namespace pta {

inline constexpr int exit_pass = 0;
inline constexpr int exit_check_failed = 1;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_interrupted = 130;
/// For each program's --help.
inline constexpr const char* exit_codes_help =
    "Exit codes: 0 pass, 1 a check failed, 2 usage, bad input or set-up, 130 interrupted (docs/bad-input.md).";

/// CLI11's parse errors as the exit codes above: --help and --version 0, a command's verdict (CLI::RuntimeError) its
/// own code, any usage error 2 (CLI11's own codes are 105 to 115). Prints what CLI11 prints.
[[nodiscard]] inline int usage_exit(const CLI::App& app, const CLI::ParseError& error) {
  const int code = app.exit(error);
  if (dynamic_cast<const CLI::RuntimeError*>(&error) != nullptr) return code;
  return code == 0 ? exit_pass : exit_bad_input;
}

} // namespace pta
