// pta-harness: the PTA test harness's command line.

#include "common/program.hpp"
#include "harness/cli/commands.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <stdexcept>
#include <unistd.h>

std::string pta::harness::own_executable() {
  char path[4096];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot find the pta-harness executable (/proc/self/exe)");
  path[n] = '\0';
  return path;
}

int main(int argc, char** argv) {
  CLI::App app{"pta-harness: test harness for pneumatic textile actuator controllers"};
  pta::program::set_up(app, "pta-harness");
  app.require_subcommand(1);
  pta::harness::add_simulate_command(app);
  pta::harness::add_map_commands(app);
  pta::harness::add_run_command(app);
  pta::harness::add_nightly_command(app);
  pta::harness::add_qualify_command(app);
  pta::harness::add_diagnose_command(app);
  pta::harness::add_replay_command(app);
  pta::harness::add_compensate_command(app);
  pta::harness::add_compare_command(app);
  pta::harness::add_schema_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RequiredError& e) {
    const std::string unknown = pta::program::unknown_command(app);
    return unknown.empty() ? pta::usage_exit(app, e)
                           : pta::usage_exit(app, CLI::ParseError(unknown, CLI::ExitCodes::ExtrasError));
  } catch (const CLI::ParseError& e) {
    return pta::usage_exit(app, e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return pta::exit_bad_input;
  }
  return 0;
}
