// pta-harness schema: the JSON Schema that every summary.json follows, for a dashboard's or CI's validator.

#include "harness/cli/commands.hpp"
#include "harness/run/run_report.hpp"

#include <cstdio>

namespace pta::harness {

void add_schema_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "schema", "print the JSON Schema of summary.json (run, nightly, compare): its fields, check kinds and units");
  program::add_examples(*command, {"pta-harness schema > summary.schema.json"});
  command->callback([] { std::printf("%s\n", summary_schema().dump(2).c_str()); });
}

} // namespace pta::harness
