#include "harness/report/junit.hpp"
#include "common/file_output.hpp"
#include "common/text_digits.hpp"
#include "harness/report/escape.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

namespace pta::harness {

const char* to_string(CaseStatus status) {
  switch (status) {
  case CaseStatus::passed: return "passed";
  case CaseStatus::failed: return "failed";
  case CaseStatus::error: return "error";
  case CaseStatus::skipped: return "skipped";
  }
  return "?";
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string utc_text(double epoch_seconds) {
  const auto seconds = static_cast<std::time_t>(std::floor(epoch_seconds));
  std::tm utc{};
  ::gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

void write_junit(const std::string& path, const std::vector<JunitSuite>& suites) {
  const auto count = [](const JunitSuite& suite, CaseStatus status) {
    return std::count_if(suite.cases.begin(), suite.cases.end(),
                         [status](const JunitCase& c) { return c.status == status; });
  };
  std::ptrdiff_t tests = 0, failures = 0, errors = 0, skipped = 0;
  double seconds = 0.0;
  for (const JunitSuite& suite : suites) {
    tests += static_cast<std::ptrdiff_t>(suite.cases.size());
    failures += count(suite, CaseStatus::failed);
    errors += count(suite, CaseStatus::error);
    skipped += count(suite, CaseStatus::skipped);
    seconds += suite.seconds;
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << fmt::format("<testsuites name=\"pta-harness\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" "
                     "time=\"{}\">\n",
                     tests, failures, errors, skipped, common::exact_text(seconds));
  for (const JunitSuite& suite : suites) {
    out << fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" "
                       "time=\"{}\" timestamp=\"{}\" hostname=\"{}\">\n",
                       escape(suite.name), suite.cases.size(), count(suite, CaseStatus::failed),
                       count(suite, CaseStatus::error), count(suite, CaseStatus::skipped),
                       common::exact_text(suite.seconds), utc_text(suite.started_at), escape(suite.host));
    if (!suite.properties.empty()) {
      out << "    <properties>\n";
      for (const auto& [name, value] : suite.properties)
        out << "      <property name=\"" << escape(name) << "\" value=\"" << escape(value) << "\"/>\n";
      out << "    </properties>\n";
    }
    for (const JunitCase& c : suite.cases) {
      out << fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{}\">", escape(suite.name), escape(c.name),
                         common::exact_text(c.seconds));
      const std::string message = escape(c.message);
      switch (c.status) {
      case CaseStatus::failed: out << "<failure message=\"" << message << "\">" << message << "</failure>"; break;
      case CaseStatus::error: out << "<error message=\"" << message << "\">" << message << "</error>"; break;
      case CaseStatus::skipped: out << "<skipped message=\"" << message << "\"/>"; break;
      case CaseStatus::passed:
        if (!c.message.empty()) out << "<system-out>" << message << "</system-out>";
        break;
      }
      out << "</testcase>\n";
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
  common::write_file(path, out.str());
}

} // namespace pta::harness
