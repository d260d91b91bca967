#pragma once
// The nightly: every scenario of its folders, each as its own `pta-harness run` process, in parallel, shardable across
// machines the way GoogleTest is; one merged JUnit XML and an index page linking each run's report, optionally a
// history of the nights with drift warnings (harness/nightly/nightly_history).

#include <cstddef>
#include <string>
#include <vector>

namespace pta::harness {

struct NightlyOptions {
  /// Folders of scenario files (*.yaml), each read flat; a scenario with `compensation:` runs through the loop.
  std::vector<std::string> scenarios;
  std::string out = "out/nightly"; ///< one folder per scenario, junit.xml, index.html; owned by this nightly alone
  std::string history;             ///< folder keeping each night's summaries; empty: no history
  int jobs = 1;                    ///< lockstep scenarios at once; the real-time ones run beside them
  int shard = 0, shards = 1;       ///< scenario file k (sorted) runs on the shard k % shards
  bool compress = false;           ///< each run's frames.log and signals.csv gzip-compressed
  /// pta-harness, started as `run FILE --out DIR` for each scenario (`compensate FILE --out DIR` for a scenario that
  /// names what the compensation loop must find, docs/compensation.md).
  std::string harness_program;
};

struct NightlyOutcome {
  size_t scenarios = 0, passed = 0; ///< of this shard
  double seconds = 0.0;             ///< s of wall time
  bool interrupted = false;         ///< SIGINT or SIGTERM stopped it: the running scenarios reported, the rest not run
};

/// Runs this shard's scenarios and writes junit.xml, index.html and nightly.json (the shard, its start and each
/// scenario's outcome and testcases, for merge_nightlies) into options.out. Throws std::runtime_error before anything
/// runs on a folder without scenarios or two scenarios of one name (one output folder each).
[[nodiscard]] NightlyOutcome run_nightly(const NightlyOptions& options);

/// The shards of one night, each a nightly's output folder, merged into `out`: one junit.xml, one index.html linking
/// each scenario's report in its shard's folder, and with `history` the night kept with every shard's summaries.
/// Throws std::runtime_error naming the folder when a shard's nightly.json is missing or unreadable, when the shards
/// are not one night's (their shard counts differ, an index repeats or one is missing) or a scenario is in two.
struct MergeOptions {
  std::vector<std::string> shards; ///< the shards' output folders
  std::string out = "out/nightly"; ///< owned by this merge alone
  std::string history;             ///< as NightlyOptions::history; empty: no history
};
[[nodiscard]] NightlyOutcome merge_nightlies(const MergeOptions& options);

} // namespace pta::harness
