#pragma once
// JUnit XML as CI servers read it (tests/junit/junit.xsd), for whatever the harness judges: a run, a nightly, a
// comparison of two builds, a compensation loop.

#include <string>
#include <utility>
#include <vector>

namespace pta::harness {

/// A testcase's outcome as CI servers show it. A failure is the build under test failing (a check, the controller
/// build ending); an error is a run that could not judge it (it could not start, the harness's own processes or the
/// machine failed, an interrupt); skipped is a check the one root cause made meaningless, with why.
enum class CaseStatus { passed, failed, error, skipped };
[[nodiscard]] const char* to_string(CaseStatus status);

/// JUnit XML as CI servers read it (tests/junit/junit.xsd): one testsuite per scenario, classname = scenario.
struct JunitCase {
  std::string name;
  CaseStatus status = CaseStatus::passed;
  std::string message;  ///< why it failed, erred or was skipped, or what passed
  double seconds = 0.0; ///< wall time of the span of the run it judges
};
struct JunitSuite {
  std::string name;
  double seconds = 0.0;    ///< wall time
  double started_at = 0.0; ///< s since the epoch (UTC)
  std::string host;
  std::vector<JunitCase> cases;
  /// <properties> of the suite, for a CI server's filters: the build (version, commit) and the run (scenario file,
  /// target, clock, seed), as summary.json's "properties" has them.
  std::vector<std::pair<std::string, std::string>> properties;
};
void write_junit(const std::string& path, const std::vector<JunitSuite>& suites);
/// The name of this host, for reports.
[[nodiscard]] std::string host_name();
/// "2026-12-17T06:55:17Z" of s since the epoch.
[[nodiscard]] std::string utc_text(double epoch_seconds);

} // namespace pta::harness
