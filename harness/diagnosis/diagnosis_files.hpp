#pragma once
// What a diagnosis leaves in its folder (docs/diagnosis.md), for `pta-harness diagnose` and pta.diagnose alike.

#include "diagnose/diagnose.hpp"
#include "harness/diagnosis/recording_reader.hpp"

#include <functional>
#include <map>
#include <string>

namespace pta::harness {

struct DiagnoseRequest {
  std::string recording; ///< signals.csv-like CSV or a frame log (candump, ASC, TRC)
  std::string plant;     ///< the nominal plant file
  std::string out = "out/diagnosis";
  std::string interface; ///< of a frame log: the interface whose frames to read; empty: the one carrying them
  diagnose::Options fit;
};

struct DiagnosisFiles {
  diagnose::Diagnosis diagnosis;
  std::string json;                         ///< diagnosis.json's text
  std::optional<FrameLogContent> frame_log; ///< what the frame log held beside the rig's frames; none for a CSV
};

/// "frame log (FORMAT): interface NAME; skipped N error, N remote, N CAN FD frames and N of other interfaces", for
/// the terminal and the report.
[[nodiscard]] std::string describe(const FrameLogContent& log);
/// "gaps: N samples missing in K gaps (M after t = T s, ...); no segment spans one".
[[nodiscard]] std::string describe_gaps(const std::vector<diagnose::Gap>& gaps);
/// "stick-slip: N breakaways in the travel, cut out of the segments" (or how to cut them), for the terminal and the
/// report.
[[nodiscard]] std::string describe_breakaways(const diagnose::Diagnosis& d);
/// "diagnosed on 8 blocks, 240 s in all, spread over the recording (0-30 s, ...)": for the terminal and the report.
[[nodiscard]] std::string describe_blocks(const std::vector<diagnose::Block>& blocks);

/// Diagnoses the recording against the plant and writes diagnosis.json, plant.yaml (the extended plant), replay.csv,
/// evidence.csv and report.html into `request.out`, which this process holds meanwhile; `progress` takes each line
/// of progress. Throws naming the file and the rule on bad input.
[[nodiscard]] DiagnosisFiles diagnose_into_folder(const DiagnoseRequest& request,
                                                  const std::function<void(const std::string&)>& progress);

/// The plant file's text with its effects section, if any, replaced by `effects`, under a comment line.
[[nodiscard]] std::string extended_plant_text(const std::string& plant_path,
                                              const std::map<std::string, double>& effects, const std::string& comment);

/// The SI unit of a candidate effect's value ("" for a relative one or an unknown name).
[[nodiscard]] std::string unit_of(const std::string& effect);

} // namespace pta::harness
