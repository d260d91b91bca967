#pragma once
// The conventions every program of the project follows (docs/conventions.md): its name on stderr's log lines,
// --version (version and git commit of the build), -v / -q / --log-level and SPDLOG_LEVEL, the exit codes in --help,
// and a bash completion script generated from its CLI11 definitions.

#include "common/exit_codes.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace pta::program {

/// "0.1.0 (commit 0123456789ab)": the version and the git commit the build was made from.
[[nodiscard]] std::string version();

/// Sets up `app` as the program `name`: the default logger writes to stderr under that name (stdout carries data),
/// at the level SPDLOG_LEVEL gives (spdlog's syntax: "debug", "warn", ...; info without it) unless -v (debug),
/// -q (warnings and errors only) or --log-level LEVEL says otherwise, in any position after the program's name;
/// --version prints "NAME VERSION (commit C)"; --bash-completion prints the bash completion script; the footer
/// lists the exit codes. Call before adding the program's own options: subcommands take these options too.
void set_up(CLI::App& app, const std::string& name);

/// The range of a number option, as a file's field has one (docs/bad-input.md): text that is not a finite number
/// within [low, high] is refused naming the option, the range and its unit; the help shows "NUMBER in [low, high]
/// UNIT". Every number option of every program takes one.
[[nodiscard]] CLI::Validator within(double low, double high, const std::string& unit);

/// Where `app`'s parse failed for want of a subcommand and a word stands where it belongs: "unknown command 'WORD'
/// (did you mean 'NAME'?); the commands are: ...", the question only where one is likely meant; empty otherwise.
[[nodiscard]] std::string unknown_command(const CLI::App& app);

/// A command's examples, each a command line: shown in its --help above the exit codes and in its man page.
void add_examples(CLI::App& command, const std::vector<std::string>& examples);

/// The man page (troff) of `program` or, with `command`, of that command of it (PROGRAM-COMMAND(1)): its options as
/// --help lists them, with the same formatter; a command's example from its footer; the exit codes. `--man-pages
/// DIR` writes every page.
[[nodiscard]] std::string man_page(const CLI::App& app, const std::string& program, const CLI::App* command);

/// A bash completion script of `app` (its subcommands and options; files elsewhere), for `complete -F`.
[[nodiscard]] std::string bash_completion(const CLI::App& app, const std::string& name);

} // namespace pta::program
