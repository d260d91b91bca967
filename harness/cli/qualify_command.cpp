// pta-harness qualify FILE: new chamber geometries on the reference rig, from the geometry model: force-travel
// envelope, static travel per pressure, fastest feasible T of a move; a table and plots in an HTML report.

#include "harness/cli/commands.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/qualify/qualify_file.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace pta::harness {

void add_qualify_command(CLI::App& app) {
  struct Options {
    std::string file, out;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "qualify", "new chamber geometries on the rig: force-travel envelope, static travel, fastest feasible T");
  program::add_examples(*command, {"pta-harness qualify scenarios/qualify/geometries.yaml"});
  command->add_option("file", options->file, "qualification file (YAML, docs/qualify-file.md)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", options->out, "output folder (default out/qualify/NAME)");
  command->callback([options] {
    const QualifyFile file = load_qualify_file(options->file);
    const std::string out = options->out.empty() ? "out/qualify/" + file.name : options->out;
    const OutputFolder folder(out, {options->file});
    const model::Plant& base = *file.base;
    std::vector<Qualification> results;
    for (const auto& [name, geometry] : file.geometries) {
      results.push_back(qualify(name, base, geometry, file.request));
      const Qualification& q = results.back();
      std::printf("%-14s travel limit %6.1f mm, peak force %6.0f N, fastest T inflation %s s, deflation %s s\n",
                  q.name.c_str(), q.travel_limit * 1e3, q.peak_force,
                  number_or_none(q.shortest_inflation, "%.3f").c_str(),
                  number_or_none(q.shortest_deflation, "%.3f").c_str());
    }
    write_qualify_report(out, file, results);
    std::printf("report %s/report.html\n", out.c_str());
  });
}

} // namespace pta::harness
