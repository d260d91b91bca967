#pragma once
// pta-harness compare A B: two run folders, or two nightly folders, side by side. Every testcase of each scenario
// with its value in A and B and how far B moved toward its limit; the first frame where the two frames.log differ;
// the signals of both overlaid. B is worse where a testcase A passed fails, errs, is skipped or is missing in B, or
// where a check's value moved toward its limit by more than the tolerance (a fraction of the limit). Written as a
// run's reports are: junit.xml (one testcase per compared testcase), summary.json and report.html.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace pta::harness {

/// One testcase of a scenario in A and in B.
struct CaseComparison {
  std::string name;
  std::string status_a, status_b;         ///< "passed", "failed", "error", "skipped", or "absent"
  std::optional<double> value_a, value_b; ///< a check's value, in `unit`
  std::string unit;                       ///< SI unit of the values ("1" for a fraction or count); "" without one
  nlohmann::ordered_json limit;           ///< the check's limit in A, as summary.json has it; null without one
  /// How far B's value moved toward the limit, as a fraction of the limit (its width for a range); negative:
  /// away from it. None without both values or without a numeric limit (a check of an expected yes or no).
  std::optional<double> toward_limit;
  bool worse = false;
  std::string verdict; ///< in words: "worse: passed in A, failed in B", "unchanged", ...
};

/// Where the two frames.log first differ: the frame (time from each log's first frame, interface, id and data) or
/// the end of one log.
struct FrameDifference {
  size_t line = 0;    ///< 1-based frame number in both logs
  double at_a = -1.0; ///< s after A's first frame; negative where A's log ended
  double at_b = -1.0; ///< s after B's first frame; negative where B's log ended
  std::string a, b;   ///< the frames as candump lines stamped from their log's first frame, or "(the log ends)"
};

struct ScenarioComparison {
  std::string name;
  std::string folder_a, folder_b; ///< "" where the scenario has no run
  std::vector<CaseComparison> cases;
  /// The frames: nullopt when identical or not compared; `frames_note` says which ("identical: 30109 frames").
  std::optional<FrameDifference> frames;
  std::string frames_note;
  bool signals_identical = false; ///< signals.csv byte for byte
  [[nodiscard]] bool worse() const;
};

struct Comparison {
  std::string a, b;       ///< the folders compared
  double tolerance = 0.0; ///< fraction of a check's limit that B may move toward it
  std::vector<ScenarioComparison> scenarios;
  [[nodiscard]] bool worse() const;
};

/// What `pta-harness compare` and pta.compare are asked: two folders, or two controller builds and a scenario.
struct CompareRequest {
  std::string a, b;                ///< run folders, nightly folders, or controller builds (executables)
  std::string scenario;            ///< with two builds: the scenario each runs, into OUT/a and OUT/b
  std::string out = "out/compare"; ///< report.html, junit.xml, summary.json
  double tolerance = 0.0;          ///< fraction of a check's limit
  std::string bin_dir;             ///< where pta-emulator and pta-bus are, for runs of two builds
};
struct CompareOutcome {
  Comparison comparison;
  bool interrupted = false; ///< a run of a build was interrupted: nothing compared
};
/// Takes the output folder (one process per output folder), runs the two builds when A and B are files, compares
/// and writes the reports. Throws std::runtime_error (bad input: naming what and where), FolderBusy.
[[nodiscard]] CompareOutcome compare_into_folder(const CompareRequest& request);

/// A and B, each a run folder (summary.json in it) or a nightly folder (NAME/summary.json in it), both of one kind.
/// Throws std::runtime_error naming the folder and what it lacks, or the file and line that cannot be read.
[[nodiscard]] Comparison compare_folders(const std::string& a, const std::string& b, double tolerance);

/// Judges one testcase of A against B (exposed for its unit test).
[[nodiscard]] CaseComparison compare_case(const nlohmann::ordered_json* case_a, const nlohmann::ordered_json* check_a,
                                          const nlohmann::ordered_json* case_b, const nlohmann::ordered_json* check_b,
                                          double tolerance);

/// summary.json of the comparison (written by write_comparison): its scenarios, testcases and verdict.
[[nodiscard]] nlohmann::ordered_json comparison_json(const Comparison& comparison);

/// junit.xml, summary.json and report.html into `folder` (an OutputFolder this process holds).
void write_comparison(const std::string& folder, const Comparison& comparison);

/// A testcase's values in A and B and their difference, in the prefix of the larger: "7 um -> 8 um (+1 um)".
[[nodiscard]] std::string values_text(const CaseComparison& c);

} // namespace pta::harness
