#include "harness/scenario/scenario.hpp"

#include "common/closest_name.hpp"

#include "harness/scenario/check_kinds.hpp"

#include "harness/io/file_digest.hpp"
#include "harness/report/escape.hpp"

#include "emulator/plant_effects.hpp"

#include "common/text_digits.hpp"
#include "emulator/rig.hpp"
#include "model/file/strict_yaml.hpp"
#include "protocol/transport.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <set>
#include <utility>

namespace pta::harness {

namespace {

std::string resolve(file::YamlMap& map, const std::string& key, const std::string& folder) {
  const std::filesystem::path path = map.text(key);
  const std::string resolved =
      (path.is_absolute() ? path : std::filesystem::path(folder) / path).lexically_normal().string();
  if (!std::filesystem::is_regular_file(resolved)) map.fail(key, "no file at " + resolved);
  return resolved;
}

/// The value of `key` as it goes into signal `signal` of a MotionCommand: refused unless the DBC's range holds it, as
/// the codec would refuse to send it.
double motion_signal(file::YamlMap& map, const std::string& key, std::string_view signal) {
  const double value = map.number(key);
  for (const protocol::SignalSpec& spec : protocol::Message<protocol::MotionCommand>::spec.signals)
    if (spec.name == signal && !(value >= spec.minimum && value <= spec.maximum))
      map.fail(key, "goes on the wire as MotionCommand." + std::string(signal) + ", whose range is [" +
                        common::exact_text(spec.minimum) + ", " + common::exact_text(spec.maximum) + "] " + spec.unit +
                        " (got " + common::exact_text(value) + ")");
  return value;
}

/// A check of the `checks` list (per-move checks name one of `moves`) or of a sweep's `each_move` list (per-move
/// checks only; the sweep assigns the moves).
enum class CheckList { checks, each_move };
Check read_check(file::YamlMap& map, size_t moves, CheckList list) {
  Check c;
  c.kind = map.text("check");
  const CheckKind* kind = check_kind(c.kind);
  if (kind == nullptr || !kind->written) {
    std::vector<std::string> written;
    for (const CheckKind& k : check_kinds)
      if (k.written) written.emplace_back(k.name);
    const std::string meant = common::closest_name(c.kind, written);
    std::string list;
    for (const std::string& name : written) list += (list.empty() ? "" : ", ") + name;
    map.fail("check", "unknown check '" + c.kind + "'" + (meant.empty() ? "" : " (did you mean '" + meant + "'?)") +
                          "; the checks are: " + list);
  }
  if (kind->scope == CheckScope::move && list == CheckList::checks) {
    c.move = map.integer("move");
    if (c.move < 1 || static_cast<size_t>(c.move) > moves)
      map.fail("move", "must name one of the " + std::to_string(moves) + " moves (1-based)");
  } else if (kind->scope == CheckScope::run && list == CheckList::each_move) {
    map.fail("check", "a sweep's each_move checks look at one move; '" + c.kind + "' looks at the whole run");
  }
  switch (kind->limit) {
  case CheckLimit::expected: {
    const std::string expected = map.text("expected");
    if (expected != "true" && expected != "false") map.fail("expected", "must be true or false");
    c.limits.expected = expected == "true";
    break;
  }
  case CheckLimit::below_or_above:
    if (map.has("above")) c.limits.at_least = map.not_negative("above");
    else c.limits.at_most = map.not_negative("below");
    break;
  case CheckLimit::range: std::tie(c.limits.at_least, c.limits.at_most) = map.interval("range"); break;
  case CheckLimit::at_most: c.limits.at_most = map.not_negative("below"); break;
  case CheckLimit::below: c.limits.below = map.positive("below"); break;
  }
  read_check_parameters(map, c);
  map.finish();
  return c;
}

/// The sweep's moves: from the start level, each judged move of shrinking T, a rest, the slow move back, a rest.
void read_sweep(file::YamlMap& root, Scenario& s) {
  file::YamlMap map = root.map("sweep");
  Sweep sweep;
  const std::string direction = map.text("direction");
  if (direction != "inflation" && direction != "deflation")
    map.fail("direction", "must be inflation or deflation (got '" + direction + "')");
  sweep.inflation = direction == "inflation";
  std::tie(sweep.low, sweep.high) = map.interval("between");
  if (sweep.low < 0.0 || sweep.high > 0.2) map.fail("between", "must lie in [0, 0.2] m");
  sweep.durations = map.numbers("durations");
  if (sweep.durations.empty()) map.fail("durations", "must list at least one T");
  for (size_t k = 0; k < sweep.durations.size(); ++k)
    if (!(sweep.durations[k] >= 1e-3 && sweep.durations[k] <= 600.0) ||
        (k > 0 && !(sweep.durations[k] < sweep.durations[k - 1])))
      map.fail("durations", "must lie in [0.001, 600] s and shrink strictly (item " + std::to_string(k) + ")");
  const double start = map.within("start", 0.0, 60.0, 0.5);
  const double rest = map.within("rest", 0.0, 60.0, 1.0);
  const double return_duration = map.within("return_duration", 0.01, 60.0, 2.0);
  sweep.shortest_at_most = map.positive("shortest_at_most");
  sweep.shortest_at_least = map.within("shortest_at_least", 0.0, sweep.shortest_at_most, 0.0);
  std::vector<Check> each_move;
  for (int k = 0; map.has_item("each_move", k); ++k) {
    file::YamlMap check = map.item("each_move", k);
    each_move.push_back(read_check(check, 0, CheckList::each_move));
  }
  if (each_move.empty()) map.fail("each_move", "must list at least one check: they decide which T passes");
  map.finish();
  if (root.has("moves") || root.has("duration") || root.has("initial_position"))
    root.fail("sweep", "makes the moves, the duration and the initial position; the scenario cannot give them too");

  const double from = sweep.inflation ? sweep.low : sweep.high, to = sweep.inflation ? sweep.high : sweep.low;
  s.initial_position = from;
  double t = start;
  for (const double T : sweep.durations) {
    s.moves.push_back({t, to, T});
    sweep.judged_moves.push_back(static_cast<int>(s.moves.size()));
    for (Check c : each_move) {
      c.move = sweep.judged_moves.back();
      c.probe = true;
      s.checks.push_back(c);
    }
    t += T + rest;
    s.moves.push_back({t, from, return_duration});
    t += return_duration + rest;
  }
  s.duration = t;
  s.sweep = sweep;
}

/// The value of `values` whose name is `name`.
template <typename Enum>
std::optional<Enum> named_value(const std::string& name, std::initializer_list<Enum> values) {
  for (const Enum value : values)
    if (name == to_string(value)) return value;
  return std::nullopt;
}

/// Why `kind` names no injection. The five once named apart from their quantity are told their one
/// name: "supply_drop" is one letter from supply_droop, a different effect, so a guess would mislead.
std::string unknown_injection(const std::string& kind) {
  constexpr std::pair<std::string_view, std::string_view> renamed[] = {{"drop", "drop_probability"},
                                                                       {"duplicate", "duplicate_probability"},
                                                                       {"corrupt", "corrupt_probability"},
                                                                       {"supply_drop", "supply_loss"},
                                                                       {"leak", "leak_conductance"}};
  for (const auto& [old_name, name] : renamed)
    if (kind == old_name)
      return fmt::format("'{}' is now named '{}', the name its quantity has in plant files and on the wire", kind,
                         name);
  return "unknown fault or effect '" + kind + "'";
}

} // namespace

const char* to_string(Target target) {
  switch (target) {
  case Target::emulator: return "emulator";
  case Target::inproc: return "inproc";
  case Target::rig: return "rig";
  }
  return "?";
}

const char* to_string(Clock clock) { return clock == Clock::lockstep ? "lockstep" : "real_time"; }
const char* to_string(ExpectedCause cause) {
  return cause == ExpectedCause::check_failed ? "check_failed" : "controller_killed";
}

const char* to_string(ExpectedCompensation expected) {
  switch (expected) {
  case ExpectedCompensation::none: return "none";
  case ExpectedCompensation::gain: return "gain";
  case ExpectedCompensation::refused: return "refused";
  }
  return "none";
}

bool has_faults(const Scenario& scenario) {
  return !scenario.effects.empty() || !scenario.injections.empty() || scenario.kill_controller_at >= 0.0;
}

Scenario without_faults(Scenario scenario) {
  scenario.effects.clear();
  scenario.injections.clear();
  scenario.kill_controller_at = -1.0;
  return scenario;
}

namespace {

/// expect_failure and compensation: what the scenario shows on purpose.
void read_expectations(file::YamlMap& root, Scenario& s) {
  if (root.has("expect_failure")) {
    const auto expected_map = [&root] {
      try {
        return root.map("expect_failure");
      } catch (const file::FileError&) { // a testcase name alone, as before causes were named
        root.fail("expect_failure", "must be {testcase: NAME, cause: check_failed or controller_killed}");
      }
    };
    file::YamlMap expected = expected_map();
    s.expect_failure = expected.text("testcase");
    const std::string cause = expected.text("cause");
    if (const auto named = named_value(cause, {ExpectedCause::check_failed, ExpectedCause::controller_killed}))
      s.expect_cause = *named;
    else expected.fail("cause", "must be check_failed or controller_killed (got '" + cause + "')");
    expected.finish();
  }
  if (root.has("compensation")) {
    const std::string expected = root.text("compensation");
    if (const auto named = named_value(expected, {ExpectedCompensation::gain, ExpectedCompensation::refused}))
      s.compensation = *named;
    else root.fail("compensation", "must be gain or refused (got '" + expected + "')");
  }
  if (root.has("cut_breakaways")) {
    if (s.compensation == ExpectedCompensation::none)
      root.fail("cut_breakaways", "is for pta-harness compensate's diagnosis: it needs a compensation field");
    s.cut_breakaways = root.boolean("cut_breakaways");
  }
}

/// target, rig_transport and clock, and the clocks each target can run on.
void read_target(file::YamlMap& root, Scenario& s) {
  const std::string target = root.text("target", "emulator");
  if (const auto named = named_value(target, {Target::emulator, Target::inproc, Target::rig})) s.target = *named;
  else root.fail("target", "must be emulator, inproc or rig (got '" + target + "')");
  if (s.target == Target::rig) {
    s.rig_transport = root.text("rig_transport");
    const protocol::TransportKind* kind = protocol::find_transport_kind(s.rig_transport);
    if (kind == nullptr || !kind->between_processes)
      root.fail("rig_transport", "must be " + protocol::transport_syntax(true) + " (got '" + s.rig_transport + "')");
  }
  const std::string clock = root.text("clock", "lockstep");
  if (const auto named = named_value(clock, {Clock::lockstep, Clock::real_time})) s.clock = *named;
  else root.fail("clock", "must be lockstep or real_time (got '" + clock + "')");
  if (s.target == Target::rig && s.clock == Clock::lockstep && root.has("clock"))
    root.fail("clock", "a rig runs in real time only");
  if (s.target == Target::inproc && s.clock == Clock::real_time) root.fail("clock", "inproc runs in lockstep only");
  if (s.target == Target::rig) s.clock = Clock::real_time;
}

/// duration and initial_position, or the sweep that sets them.
void read_duration(file::YamlMap& root, Scenario& s) {
  if (root.has("sweep")) {
    read_sweep(root, s);
  } else {
    s.duration = root.positive("duration");
    s.initial_position = root.within("initial_position", 0.0, 0.2, 0.018);
  }
  if (s.duration > max_duration)
    root.fail(root.has("sweep") ? "sweep" : "duration", "the run would last " + common::exact_text(s.duration) +
                                                            " s; at most " + common::exact_text(max_duration) + " s");
}

/// The emulator's sensor noise, seed, hidden effects and the controller's kill.
void read_emulator(file::YamlMap& root, Scenario& s) {
  if (root.has("emulator")) {
    file::YamlMap emulator = root.map("emulator");
    s.position_noise = emulator.within("position_noise", 0.0, 1e-3, 0.0);
    s.pressure_noise = emulator.within("pressure_noise", 0.0, 1e4, 0.0);
    s.seed = static_cast<unsigned>(emulator.within("seed", 0, 1e9, 1));
    if (emulator.has("effects")) {
      file::YamlMap effects = emulator.map("effects");
      s.effects = emulator::read_effects(effects, true);
    }
    if (emulator.has("kill_controller_at")) s.kill_controller_at = emulator.not_negative("kill_controller_at");
    emulator.finish();
  }
}

/// The moves, each after the previous one and within the duration.
void read_moves(file::YamlMap& root, Scenario& s) {
  for (int k = 0; root.has_item("moves", k); ++k) {
    file::YamlMap move = root.item("moves", k);
    ScenarioMove m;
    m.at = move.not_negative("at");
    m.target = motion_signal(move, "target", "TargetPosition");
    m.duration = motion_signal(move, "duration", "TransitionTime");
    move.finish();
    if (!s.moves.empty() && m.at < s.moves.back().at + s.moves.back().duration)
      move.fail("at", "starts before the previous move ends");
    if (m.at + m.duration > s.duration) move.fail("at", "the move ends after the scenario's duration");
    s.moves.push_back(m);
  }
}

/// The injections, each of a declared kind and within its range.
void read_injections(file::YamlMap& root, Scenario& s) {
  for (int k = 0; root.has_item("injections", k); ++k) {
    file::YamlMap injection = root.item("injections", k);
    Injection i;
    i.at = injection.not_negative("at");
    i.kind = injection.text("kind");
    const emulator::Condition* condition = emulator::injection_named(i.kind);
    if (condition == nullptr) injection.fail("kind", unknown_injection(i.kind));
    i.value = injection.number("value");
    if (!condition->allows(i.value))
      injection.fail("value",
                     i.kind + " must lie in " + condition->range_text() + " (got " + common::exact_text(i.value) + ")");
    injection.finish();
    s.injections.push_back(i);
  }
}

/// The checks, or no_checks saying why there are none: PASS means the scenario was judged.
void read_checks(file::YamlMap& root, Scenario& s) {
  for (int k = 0; root.has_item("checks", k); ++k) {
    file::YamlMap check = root.item("checks", k);
    s.checks.push_back(read_check(check, s.moves.size(), CheckList::checks));
  }
  // PASS means the scenario was judged: one without a check of its own says why (a recording for diagnosis).
  const std::string no_checks = root.text("no_checks", "");
  if (s.checks.empty() && no_checks.empty())
    root.fail("checks", "none: a scenario without a check would pass having judged nothing; list one, or say why "
                        "there is none in no_checks: REASON");
  if (!s.checks.empty() && !no_checks.empty()) root.fail("no_checks", "the scenario has checks");
}

/// What the fields allow only together.
void check_consistency(file::YamlMap& root, Scenario& s) {
  if (!s.expect_failure.empty() && s.expect_cause == ExpectedCause::controller_killed &&
      (s.kill_controller_at < 0.0 || s.expect_failure != std::string("process ") + controller_process_name))
    root.fail("expect_failure", std::string("cause controller_killed: needs emulator.kill_controller_at and testcase "
                                            "'process ") +
                                    controller_process_name + "'");
  if (s.target == Target::inproc && !s.controller_build.empty())
    root.fail("controller_build", "inproc links the project's controller in; a build of its own needs target emulator");
  if (s.target == Target::rig && (!s.effects.empty() || !s.injections.empty() || s.kill_controller_at >= 0.0))
    root.fail("target", "faults and hidden effects are for the emulator only, never a rig");
}

} // namespace

Scenario load_scenario(const std::string& path) {
  const std::string text = file::read_file_text(path);
  file::YamlMap root = file::YamlMap::load_text(text, path);
  const std::string folder = std::filesystem::path(path).parent_path().string();
  Scenario s;
  s.file = path;
  s.file_sha256 = sha256_hex(text);
  s.name = root.text("name");
  // The name is a folder of the output (out/NAME, a nightly's NAME/): one path component, nothing that climbs out.
  if (!is_plain_name(s.name)) root.fail("name", plain_name_rule(s.name));
  s.description = root.text("description", "");
  s.plant_path = resolve(root, "plant", folder);
  s.controller_path = resolve(root, "controller", folder);
  s.controller_build = root.text("controller_build", "");
  read_expectations(root, s);
  read_target(root, s);
  read_duration(root, s);
  read_emulator(root, s);
  read_moves(root, s);
  read_injections(root, s);
  read_checks(root, s);
  root.finish();
  check_consistency(root, s);
  return s;
}

} // namespace pta::harness
