#include "harness/nightly/nightly.hpp"
#include "common/file_output.hpp"

#include "harness/io/child_process.hpp"
#include "harness/io/interrupt.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/nightly/nightly_history.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/report/junit.hpp"
#include "harness/run/run.hpp"
#include "harness/scenario/scenario.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sstream>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <thread>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;

struct Entry {
  std::string file;
  std::string name; ///< the scenario's name (its output folder), or the file's stem when it did not load
  std::string expect_failure;
  ExpectedCause expect_cause = ExpectedCause::check_failed;
  double kill_controller_at = -1.0; ///< s
  std::string refused;              ///< why the scenario did not load: an error
  std::string not_run;              ///< why a scenario that loaded is not run here (a rig's): skipped
  bool real_time = false;           ///< paced by the clock, not by the cores: runs beside the --jobs lockstep ones
  double emulated = 0.0;            ///< s of emulated time: a lockstep run's cost, to start the longest first
  bool loop = false;                ///< runs through `pta-harness compensate` (the scenario's `compensation`)
  std::unique_ptr<ChildProcess> process;
  JunitSuite suite;
  bool judged = false;
  bool passed = false;
  std::string outcome; ///< in words, for the index
  double seconds = 0.0;
  std::string folder; ///< its output folder as the index links it; empty: the nightly's out/NAME
};

const CaseStatus case_statuses[] = {CaseStatus::passed, CaseStatus::failed, CaseStatus::error, CaseStatus::skipped};

/// Testcases as summary.json and nightly.json write them.
std::vector<JunitCase> testcases_of(const nlohmann::json& cases) {
  std::vector<JunitCase> out;
  for (const nlohmann::json& c : cases) {
    const std::string status = c.at("status").get<std::string>();
    const auto found = std::find_if(std::begin(case_statuses), std::end(case_statuses),
                                    [&](CaseStatus s) { return status == to_string(s); });
    if (found == std::end(case_statuses)) throw std::runtime_error("testcase status '" + status + "'");
    out.push_back(
        {c.at("name").get<std::string>(), *found, c.at("message").get<std::string>(), c.at("time_s").get<double>()});
  }
  return out;
}

/// The pta-harness command that runs the entry: the compensation loop for a scenario that names what it must find.
std::string command_of(const Entry& e) { return e.loop ? "pta-harness compensate" : "pta-harness run"; }

/// Whether the expected testcase failed for the expected cause, as summary.json says; "" when it did, else why not.
std::string cause_missing(const Entry& e, const nlohmann::json& summary) {
  if (e.expect_cause == ExpectedCause::controller_killed) {
    for (const nlohmann::json& p : summary.at("processes"))
      if (p.at("name") == controller_process_name && p.value("by_scenario", false) &&
          std::abs(p.at("at_s").get<double>() - e.kill_controller_at) <= 0.01)
        return "";
    return fmt::format("the controller was not ended by the scenario's kill at t = {} s", e.kill_controller_at);
  }
  for (const nlohmann::json& c : summary.at("checks"))
    if (c.at("name") == e.expect_failure && !c.at("passed").get<bool>() && c.at("skipped").get<std::string>().empty())
      return "";
  return "no check of that name was judged beyond its limit";
}

/// The run's testcases as its summary.json has them, with its expected failure counted as passing when it failed
/// for the cause the scenario names.
void judge(Entry& e, const std::string& folder) {
  e.judged = true;
  e.suite.name = e.name;
  const std::string summary_path = folder + "/summary.json";
  nlohmann::json summary;
  try {
    std::ifstream in(summary_path);
    if (!in) throw std::runtime_error("cannot be read");
    summary = nlohmann::json::parse(in);
    e.suite.seconds = summary.at("wall_s").is_number() ? summary.at("wall_s").get<double>() : 0.0;
    e.suite.started_at = summary.at("started_at").get<double>();
    e.suite.host = summary.at("host").get<std::string>();
    for (const auto& [name, value] : summary.at("properties").items())
      e.suite.properties.emplace_back(name, value.get<std::string>());
    e.suite.cases = testcases_of(summary.at("testcases"));
  } catch (const std::exception& error) {
    e.suite.cases = {{"run completes", CaseStatus::error,
                      command_of(e) + " " + e.process->how_it_ended() + " without a readable " + summary_path + " (" +
                          error.what() + "; see " + folder + ".log)",
                      0.0}};
    e.outcome = "no summary: " + command_of(e) + " " + e.process->how_it_ended();
    return;
  }
  e.seconds = e.suite.seconds;
  std::vector<std::string> failing;
  bool expected_seen = e.expect_failure.empty();
  const std::string why_not = e.expect_failure.empty() ? "" : cause_missing(e, summary);
  for (JunitCase& c : e.suite.cases)
    if (c.status == CaseStatus::failed && c.name == e.expect_failure && why_not.empty()) {
      c.status = CaseStatus::passed;
      c.message = "failed as the scenario expects (" + std::string(to_string(e.expect_cause)) + "): " + c.message;
      expected_seen = true;
    } else if (c.status == CaseStatus::failed && c.name == e.expect_failure) {
      failing.push_back(c.name);
      c.message = "failed, but not for the cause the scenario expects (" + std::string(to_string(e.expect_cause)) +
                  "): " + why_not + "; " + c.message;
      expected_seen = true;
    } else if (c.status == CaseStatus::failed || c.status == CaseStatus::error) {
      failing.push_back(c.name + (c.status == CaseStatus::error ? " (error)" : ""));
    }
  if (!expected_seen) {
    e.suite.cases.push_back({"expected failure: " + e.expect_failure, CaseStatus::failed,
                             "the scenario expects '" + e.expect_failure + "' to fail; it did not", 0.0});
    failing.push_back(e.suite.cases.back().name);
  }
  e.passed = failing.empty();
  e.outcome = e.passed ? (e.expect_failure.empty() ? "pass" : "pass (failed as expected: " + e.expect_failure + ")")
                       : "FAIL: " + std::to_string(failing.size()) + " failing: " + failing.front() +
                             (failing.size() > 1 ? ", ..." : "");
}

void write_index(const std::string& path, const std::vector<Entry>& entries, const std::string& shards, double seconds,
                 const std::string& history) {
  std::ostringstream out;
  size_t passed = 0;
  for (const Entry& e : entries) passed += e.passed ? 1 : 0;
  out << html_page_start("PTA nightly") << "<h1>PTA nightly: " << passed << " of " << entries.size()
      << " scenarios pass</h1>\n<p>" << escape(shards) << "; " << fmt::format("{:.1f}", seconds)
      << " s wall; <a href=\"junit.xml\">junit.xml</a>.</p>\n"
      << "<table><tr><th>scenario</th><th>outcome</th><th>wall [s]</th><th>file</th></tr>\n";
  for (const Entry& e : entries) {
    const std::string folder = e.folder.empty() ? e.name : e.folder;
    const bool has_report = fs::exists(fs::path(path).parent_path() / folder / "report.html");
    out << "<tr><td>"
        << (has_report ? "<a href=\"" + escape(folder) + "/report.html\">" + escape(e.name) + "</a>" : escape(e.name))
        << "</td><td class=\"" << (e.passed ? "pass" : "fail") << "\">" << escape(e.outcome) << "</td><td>"
        << fmt::format("{:.1f}", e.seconds) << "</td><td><code>" << escape(e.file) << "</code></td></tr>\n";
  }
  out << "</table>\n" << history << html_page_end;
  common::write_file(path, out.str());
}

/// This shard's entries, every file loaded first: two scenarios of one name would share an output folder, whichever
/// shards run them, and the nightly is refused before anything runs.
std::vector<Entry> load_entries(const NightlyOptions& options) {
  std::vector<std::string> files;
  for (const std::string& folder : options.scenarios)
    for (const auto& item : fs::directory_iterator(folder))
      if (item.is_regular_file() && item.path().extension() == ".yaml") files.push_back(item.path().string());
  std::sort(files.begin(), files.end());
  // A nightly of nothing would pass and show a CI server nothing: no scenario is an error, not "0 of 0 pass".
  if (files.empty())
    throw std::runtime_error(fmt::format("{}: no scenario files (*.yaml) to run", fmt::join(options.scenarios, ", ")));
  std::vector<Entry> entries;
  std::map<std::string, std::string> file_of_name;
  for (size_t k = 0; k < files.size(); ++k) {
    Entry e;
    e.file = files[k];
    e.name = fs::path(files[k]).stem().string();
    try {
      const Scenario s = load_scenario(files[k]);
      e.name = s.name;
      e.expect_failure = s.expect_failure;
      e.expect_cause = s.expect_cause;
      e.kill_controller_at = s.kill_controller_at;
      e.real_time = s.clock == Clock::real_time;
      e.loop = s.compensation != ExpectedCompensation::none;
      e.emulated = e.loop ? 3.0 * s.duration : s.duration; // the loop runs it before, clean and after
      if (s.target == Target::rig) e.not_run = "a rig scenario: run it with pta-harness run --rig";
    } catch (const std::exception& error) {
      e.refused = error.what();
    }
    // Each scenario's folder sits beside the nightly's own files: a name must not be one of them, nor climb out.
    if (!is_plain_name(e.name))
      throw std::runtime_error("nightly: " + e.file + ": the scenario's name " + plain_name_rule(e.name));
    if (e.name == "junit.xml" || e.name == "index.html")
      throw std::runtime_error("nightly: " + e.file + ": the scenario's name '" + e.name +
                               "' is the nightly's own file of that name: rename it");
    if (const auto [named, fresh] = file_of_name.emplace(e.name, e.file); !fresh)
      throw std::runtime_error("nightly: " + named->second + " and " + e.file + " are both named '" + e.name +
                               "' (each scenario's output folder is its name): rename one");
    if (static_cast<int>(k % static_cast<size_t>(options.shards)) != options.shard) continue; // k % total
    if (!e.refused.empty()) spdlog::error("nightly: {}", e.refused);
    entries.push_back(std::move(e));
  }
  return entries;
}

/// The order of starting. Real-time scenarios wait on the clock, not on a core: they start first and run beside the
/// lockstep ones, which take the --jobs slots, longest first so that no long one starts last (the saturation sweeps,
/// 45 s emulated each, started last took the nightly from 10 to 11.3 s). The index and JUnit keep the files' order.
std::vector<size_t> start_order(const std::vector<Entry>& entries) {
  std::vector<size_t> order(entries.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const Entry &x = entries[a], &y = entries[b];
    return x.real_time != y.real_time ? x.real_time : !x.real_time && x.emulated > y.emulated;
  });
  return order;
}

/// An entry that is judged without a process: `suite` holds its one testcase.
void settle_without_running(Entry& e, JunitCase only, std::string outcome, bool passed) {
  e.suite = {e.name, 0.0, epoch_now(), host_name(), {std::move(only)}, {}};
  e.outcome = std::move(outcome);
  e.passed = passed;
}

/// Starts and judges every entry, `jobs` lockstep runs at once; true when an interrupt stopped it.
bool run_entries(std::vector<Entry>& entries, const NightlyOptions& options) {
  const std::vector<size_t> order = start_order(entries);
  size_t next = 0, running = 0, done = 0; // running: lockstep scenarios
  catch_interrupts();
  bool interrupted = false;
  while (done < entries.size()) {
    if (!interrupted && interrupt_signal() != 0) {
      // Each running scenario stops in order (its own SIGTERM handling) and reports; the rest are not started.
      interrupted = true;
      spdlog::warn("nightly: {}: stopping {} running scenarios, {} not started", strsignal(interrupt_signal()), running,
                   entries.size() - next);
      for (Entry& e : entries)
        if (e.process) e.process->terminate();
      for (; next < entries.size(); ++next, ++done)
        settle_without_running(entries[order[next]],
                               {"run completes", CaseStatus::skipped, "not run: the nightly was interrupted", 0.0},
                               "not run: the nightly was interrupted", false);
    }
    while (next < entries.size() && (entries[order[next]].real_time || running < static_cast<size_t>(options.jobs))) {
      Entry& e = entries[order[next++]];
      if (!e.refused.empty()) {
        settle_without_running(e, {"scenario loads", CaseStatus::error, e.refused, 0.0}, "ERROR: " + e.refused, false);
        ++done;
        continue;
      }
      if (!e.not_run.empty()) {
        settle_without_running(e, {"run completes", CaseStatus::skipped, e.not_run, 0.0}, "skipped: " + e.not_run,
                               true);
        ++done;
        continue;
      }
      const std::string folder = options.out + "/" + e.name;
      // A nightly that dies stops each run in order (SIGTERM), as an interrupt does.
      std::vector<std::string> arguments{options.harness_program, e.loop ? "compensate" : "run", e.file, "--out",
                                         folder};
      if (options.compress) arguments.emplace_back("--compress");
      e.process = std::make_unique<ChildProcess>("scenario " + e.name, arguments, folder + ".log", 0, SIGTERM);
      if (!e.real_time) ++running;
    }
    for (Entry& e : entries)
      if (e.process && !e.judged && !e.process->running()) {
        judge(e, options.out + "/" + e.name);
        spdlog::info("nightly: {}: {} ({:.1f} s)", e.name, e.outcome, e.seconds);
        if (!e.real_time) --running;
        ++done;
      }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return interrupted;
}

nlohmann::ordered_json suite_json(const JunitSuite& s) {
  nlohmann::ordered_json cases = nlohmann::ordered_json::array(), properties = nlohmann::ordered_json::object();
  for (const JunitCase& c : s.cases)
    cases.push_back({{"name", c.name}, {"status", to_string(c.status)}, {"message", c.message}, {"time_s", c.seconds}});
  for (const auto& [name, value] : s.properties) properties[name] = value;
  return {{"name", s.name}, {"seconds", s.seconds},     {"started_at", s.started_at},
          {"host", s.host}, {"properties", properties}, {"testcases", cases}};
}

JunitSuite suite_of(const nlohmann::json& j) {
  JunitSuite s{j.at("name").get<std::string>(), j.at("seconds").get<double>(),   j.at("started_at").get<double>(),
               j.at("host").get<std::string>(), testcases_of(j.at("testcases")), {}};
  for (const auto& [name, value] : j.at("properties").items())
    s.properties.emplace_back(name, value.get<std::string>());
  return s;
}

/// nightly.json: what a merge of the shards needs of this one.
void write_shard_file(const std::string& out, const std::vector<Entry>& entries, const NightlyOptions& options,
                      double started_at, double seconds) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Entry& e : entries)
    list.push_back({{"name", e.name},
                    {"file", e.file},
                    {"outcome", e.outcome},
                    {"passed", e.passed},
                    {"seconds", e.seconds},
                    {"suite", suite_json(e.suite)}});
  const nlohmann::ordered_json shard = {
      {"program", "pta-harness nightly"}, {"shard", options.shard}, {"shards", options.shards},
      {"started_at", started_at},         {"seconds", seconds},     {"entries", list}};
  common::write_file(out + "/nightly.json", shard.dump(2) + "\n");
}

/// The history section of tonight's index, the drifts warned on the terminal.
std::string keep_history(const std::string& dir, double started_at,
                         const std::vector<std::pair<std::string, std::string>>& summaries) {
  const std::vector<CheckHistory> checks = keep_night(dir, started_at, summaries);
  for (const CheckHistory& h : checks)
    if (!h.drift.empty()) spdlog::warn("nightly: {}: {}: drift: {}", h.scenario, h.check, h.drift);
  return history_html(checks);
}

size_t passed_of(const std::vector<Entry>& entries) {
  return static_cast<size_t>(std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return e.passed; }));
}

} // namespace

NightlyOutcome run_nightly(const NightlyOptions& options) {
  std::vector<Entry> entries = load_entries(options);
  std::vector<std::string> inputs = options.scenarios;
  inputs.push_back(options.history);
  const OutputFolder folder(options.out, inputs);
  spdlog::info("nightly: {} scenarios (shard {} of {}), {} at once, into {}", entries.size(), options.shard,
               options.shards, options.jobs, options.out);
  const auto start = std::chrono::steady_clock::now();
  const double started_at = epoch_now(); // s since the epoch: the night's name in --history
  NightlyOutcome outcome;
  outcome.interrupted = run_entries(entries, options);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<JunitSuite> suites;
  for (const Entry& e : entries) suites.push_back(e.suite);
  write_junit(options.out + "/junit.xml", suites);
  write_shard_file(options.out, entries, options, started_at, outcome.seconds);
  std::string history;
  if (!options.history.empty()) {
    std::vector<std::pair<std::string, std::string>> summaries;
    for (const Entry& e : entries) summaries.emplace_back(e.name, options.out + "/" + e.name + "/summary.json");
    history = keep_history(options.history, started_at, summaries);
  }
  write_index(options.out + "/index.html", entries, fmt::format("Shard {} of {}", options.shard, options.shards),
              outcome.seconds, history);
  outcome.scenarios = entries.size();
  outcome.passed = passed_of(entries);
  return outcome;
}

NightlyOutcome merge_nightlies(const MergeOptions& options) {
  std::vector<std::string> inputs = options.shards;
  inputs.push_back(options.history);
  const OutputFolder folder(options.out, inputs);
  std::vector<Entry> entries;
  std::vector<std::pair<std::string, std::string>> summaries;
  std::map<std::string, std::string> shard_of_name;
  std::set<int> indexes;
  int shards = 0;
  double started_at = INFINITY, seconds = 0.0;
  for (const std::string& shard : options.shards) {
    const std::string path = shard + "/nightly.json";
    try {
      std::ifstream in(path);
      if (!in) throw std::runtime_error("cannot be read (is it a nightly's output folder?)");
      const nlohmann::json night = nlohmann::json::parse(in);
      const int index = night.at("shard").get<int>(), total = night.at("shards").get<int>();
      if (shards != 0 && total != shards)
        throw std::runtime_error(
            fmt::format("shard {} of {}, but {} is of {}", index, total, options.shards[0], shards));
      if (!indexes.insert(index).second)
        throw std::runtime_error(fmt::format("shard {} of {} is given twice", index, total));
      shards = total;
      started_at = std::min(started_at, night.at("started_at").get<double>());
      seconds = std::max(seconds, night.at("seconds").get<double>());
      for (const nlohmann::json& e : night.at("entries")) {
        Entry& entry = entries.emplace_back();
        entry.name = e.at("name").get<std::string>();
        entry.file = e.at("file").get<std::string>();
        entry.outcome = e.at("outcome").get<std::string>();
        entry.passed = e.at("passed").get<bool>();
        entry.seconds = e.at("seconds").get<double>();
        entry.suite = suite_of(e.at("suite"));
        if (!is_plain_name(entry.name)) throw std::runtime_error("scenario name " + plain_name_rule(entry.name));
        if (const auto [seen, fresh] = shard_of_name.emplace(entry.name, shard); !fresh)
          throw std::runtime_error("scenario '" + entry.name + "' is in " + seen->second + " too");
        entry.folder = fs::relative(fs::absolute(shard) / entry.name, fs::absolute(options.out)).string();
        summaries.emplace_back(entry.name, shard + "/" + entry.name + "/summary.json");
      }
    } catch (const std::exception& error) {
      throw std::runtime_error("nightly --merge: " + path + ": " + error.what());
    }
  }
  for (int k = 0; k < shards; ++k)
    if (!indexes.contains(k))
      throw std::runtime_error(
          fmt::format("nightly --merge: shard {} of {} is missing: every shard's folder is needed", k, shards));
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.file < b.file; });
  std::vector<JunitSuite> suites;
  for (const Entry& e : entries) suites.push_back(e.suite);
  write_junit(options.out + "/junit.xml", suites);
  const std::string history = options.history.empty() ? "" : keep_history(options.history, started_at, summaries);
  write_index(options.out + "/index.html", entries, fmt::format("{} shards merged", shards), seconds, history);
  return {entries.size(), passed_of(entries), seconds, false};
}

} // namespace pta::harness
