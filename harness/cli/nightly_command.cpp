// pta-harness nightly: the options, GoogleTest's sharding variables (GTEST_TOTAL_SHARDS, GTEST_SHARD_INDEX,
// GTEST_SHARD_STATUS_FILE) and the exit code around run_nightly (harness/nightly/nightly.hpp).

#include "common/exit_codes.hpp"
#include "common/file_output.hpp"
#include "harness/cli/commands.hpp"
#include "harness/nightly/nightly.hpp"
#include "harness/run/run.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;

/// A GoogleTest sharding variable: absent gives `fallback`; anything but a non-negative integer is an error.
int shard_variable(const char* name, int fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > 100000)
    throw std::runtime_error(std::string(name) + "=" + text + ": expected a non-negative integer");
  return static_cast<int>(value);
}

/// --scenarios left out: the working directory's scenarios/ (a source tree), else the library `cmake --install` put
/// beside the installed program.
std::vector<std::string> default_scenarios() {
  if (fs::is_directory("scenarios")) return {"scenarios"};
  const fs::path installed = (fs::path(own_executable()).parent_path() / PTA_INSTALLED_SCENARIOS).lexically_normal();
  if (fs::is_directory(installed)) return {installed.string()};
  throw std::runtime_error("nightly: no scenarios/ folder here and no installed library at " + installed.string() +
                           ": give --scenarios DIR");
}

} // namespace

void add_nightly_command(CLI::App& app) {
  auto options = std::make_shared<NightlyOptions>();
  options->jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  CLI::App* command = app.add_subcommand(
      "nightly", "run every scenario of a folder in parallel (sharded by GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX); "
                 "merged JUnit XML and an index page; exit 0 when every scenario passes");
  program::add_examples(
      *command, {"pta-harness nightly --scenarios scenarios scenarios/compensation --out out/nightly --history history",
                 "pta-harness nightly --merge out/shard-0 out/shard-1 --out out/nightly --history history"});
  auto merge = std::make_shared<MergeOptions>();
  CLI::Option* scenarios =
      command
          ->add_option(
              "--scenarios", options->scenarios,
              "folders of scenario files (*.yaml), each read flat; default: scenarios/ and scenarios/compensation/ "
              "here, else the installed library's")
          ->check(CLI::ExistingDirectory);
  CLI::Option* merging =
      command
          ->add_option("--merge", merge->shards,
                       "merge the output folders of one night's shards (each a nightly's --out) into --out: one "
                       "junit.xml and index.html, the night kept in --history; no scenario is run")
          ->check(CLI::ExistingDirectory)
          ->excludes(scenarios);
  command
      ->add_option("--out", options->out,
                   "output folder: one folder per scenario, junit.xml, index.html, nightly.json (the last given wins: "
                   "ci/nightly's default gives way to yours)")
      ->capture_default_str()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command->add_option("--history", options->history,
                      "keep each night's summaries in this folder (an artifact or cache of the CI job), plot every "
                      "check over the nights and warn of one that drifts beyond its own spread");
  command->add_flag("--compress", options->compress, compress_help)->excludes(merging);
  command->add_option("--jobs", options->jobs, "lockstep scenarios at once (the real-time ones run beside them)")
      ->capture_default_str()
      ->check(program::within(1, 256, "scenarios"));
  command->callback([options, merge] {
    if (!merge->shards.empty()) {
      merge->out = options->out;
      merge->history = options->history;
      const NightlyOutcome outcome = merge_nightlies(*merge);
      std::printf("nightly: %zu of %zu scenarios pass (%zu shards merged); index %s/index.html\n", outcome.passed,
                  outcome.scenarios, merge->shards.size(), merge->out.c_str());
      if (outcome.passed < outcome.scenarios) throw CLI::RuntimeError(exit_check_failed);
      return;
    }
    options->shards = shard_variable("GTEST_TOTAL_SHARDS", 1);
    options->shard = shard_variable("GTEST_SHARD_INDEX", 0);
    if (options->shards < 1 || options->shard >= options->shards)
      throw std::runtime_error("GTEST_SHARD_INDEX=" + std::to_string(options->shard) +
                               " must be below GTEST_TOTAL_SHARDS=" + std::to_string(options->shards));
    // GoogleTest's convention: a program that shards touches this file, so the runner knows it was honoured.
    if (const char* status = std::getenv("GTEST_SHARD_STATUS_FILE"); status != nullptr && *status != '\0')
      common::write_file(status, "");
    if (options->scenarios.empty()) options->scenarios = default_scenarios();
    options->harness_program = own_executable();
    const NightlyOutcome outcome = run_nightly(*options);
    std::printf("nightly: %zu of %zu scenarios pass (shard %d of %d, %.1f s); index %s/index.html\n", outcome.passed,
                outcome.scenarios, options->shard, options->shards, outcome.seconds, options->out.c_str());
    if (outcome.interrupted) throw CLI::RuntimeError(exit_interrupted);
    if (outcome.passed < outcome.scenarios) throw CLI::RuntimeError(exit_check_failed);
  });
}

} // namespace pta::harness
