#include "harness/run/run.hpp"

#include "emulator/plant_effects.hpp"

#include "controller/file/controller_file.hpp"
#include "emulator/rig.hpp"
#include "harness/io/interrupt.hpp"
#include "harness/run/recorder.hpp"
#include "harness/run/signals_csv.hpp"
#include "harness/run/targets.hpp"
#include "harness/scenario/checks.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/log/candump_log.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace pta::harness {

bool RunResult::passed() const {
  if (!error.empty() || interrupted_by != 0) return false;
  for (const auto& p : processes)
    if (p.failed) return false;
  for (const auto& c : checks)
    if (!c.passed && !c.check.probe && c.skipped.empty()) return false;
  return foreign_frames.empty();
}

std::string RunResult::stop_cause() const {
  if (interrupted_by != 0) return std::string("interrupted by ") + strsignal(interrupted_by);
  const ProcessReport* first = nullptr;
  for (const ProcessReport& p : processes)
    if (p.failed && (first == nullptr || p.at < first->at)) first = &p;
  if (first != nullptr) return fmt::format("{} {} at t = {:.3f} s", first->name, first->ended, first->at);
  return error;
}

double RunResult::wall_between(double from, double to) const {
  const auto wall_at = [this](double t) {
    if (wall_clock.empty()) return 0.0;
    const auto after =
        std::lower_bound(wall_clock.begin(), wall_clock.end(), t,
                         [](const std::pair<double, double>& sample, double at) { return sample.first < at; });
    if (after == wall_clock.begin()) return after->second * (after->first > 0.0 ? t / after->first : 0.0);
    if (after == wall_clock.end()) return wall_clock.back().second;
    const auto before = std::prev(after);
    return before->second + (after->second - before->second) * (t - before->first) / (after->first - before->first);
  };
  return std::max(0.0, wall_at(to) - wall_at(from));
}

std::string RunResult::verdict() const { return interrupted_by != 0 ? "interrupted" : passed() ? "pass" : "fail"; }

namespace {

namespace fs = std::filesystem;

RunSetup prepare(const Scenario& s) {
  file::ControllerFile controller_file = file::load_controller(s.controller_path);
  for (const std::string& warning : controller_file.warnings) spdlog::warn("{}", warning);
  model::Plant controller_model = file::load_plant(controller_file.model_path);
  // Acceptance runs usually give the controller the rig's own plant file: read once.
  std::error_code ignored;
  model::Plant rig_plant = fs::equivalent(controller_file.model_path, s.plant_path, ignored)
                               ? controller_model
                               : file::load_plant(s.plant_path);
  // The feedforward inverts the controller model's maps; beyond their data it extrapolates (a 0.8 mm error where the
  // inversion tracks to 0.2 um), so a move must end where the model rests inside them.
  for (size_t k = 0; k < s.moves.size(); ++k)
    if (!controller_model.rest_pressure(s.moves[k].target))
      throw std::runtime_error(s.file + ": moves[" + std::to_string(k) +
                               "].target: " + emulator::exact_text(s.moves[k].target) + " m: the controller's model " +
                               controller_file.model_path +
                               " rests there at no pressure of its maps' range, where the feedforward extrapolates");
  emulator::RigDescription rig = describe_rig(s, rig_plant);
  const double control_period = controller_file.settings.control_period;
  if (control_period != rig.settings.period)
    throw std::runtime_error(s.controller_path + ": control_period " + emulator::exact_text(control_period) +
                             " s differs from the rig's sensor period " + emulator::exact_text(rig.settings.period) +
                             " s: the controller steps once per sensor frame");
  return {std::move(controller_file), std::move(controller_model), std::move(rig_plant), std::move(rig)};
}

/// Where each complete row of the trace goes as the run records it: signals.csv, the checks, the report's rows.
struct TraceOutputs final : TraceSink {
  TraceOutputs(const Scenario& s, const std::string& signals_path, common::Encoding encoding,
               const std::vector<DefaultCheck>& defaults)
      : signals(signals_path, encoding), checks(s, defaults), report(s.duration) {}
  void add(const TraceRow& row) override {
    signals.add(row);
    checks.add(row);
    report.add(row);
  }
  SignalsCsv signals;
  CheckRunner checks;
  ReportTrace report;
};

/// One run on a target: the recorder takes every frame it brings, sends the moves and injections at their times and
/// kills the controller when the scenario says; then the checks and the files every run leaves.
/// The checks every run needs whatever the scenario lists, with their default limits unless it sets its own.
std::vector<DefaultCheck> default_checks(const Scenario& s) {
  std::vector<DefaultCheck> defaults;
  const auto default_check = [&defaults](std::string_view kind, double limit, bool only_if_cut_short) {
    Check c;
    c.kind = kind;
    c.limits.below = limit;
    defaults.push_back({c, only_if_cut_short});
  };
  default_check(SafeStateWithin::kind.name, safe_state_default_limit, true);
  if (s.clock == Clock::real_time) default_check(RigResponsive::kind.name, rig_responsive_default_limit, false);
  default_check(ControllerResponsive::kind.name, controller_responsive_default_limit, false);
  return defaults;
}

/// What the run did not reach is not judged: a run whose frames stopped before its end (`reached_s`: a process that
/// ended, even with exit 0) or that was cut short (at `cut_at`) fails, and says how much of it was judged; an
/// interrupt says so itself.
void note_what_was_not_reached(const Scenario& s, bool finished, double reached_s, double& cut_at, RunResult& result) {
  if ((finished && !result.cut_short) || result.interrupted_by != 0) return;
  if (!result.cut_short) cut_at = result.cut_at = reached_s;
  result.cut_short = true;
  const std::string cause = !result.error.empty() ? result.error : result.stop_cause();
  result.error =
      fmt::format("{}; the run ended at t = {:.3f} s of its {} s: {:.0f} % of the scenario judged",
                  cause.empty() ? "no more frames came" : cause, cut_at, s.duration, 100.0 * cut_at / s.duration);
}

/// The checks judged on the rows recorded, those a cut or a stall made meaningless skipped, and a sweep's steps.
void judge_checks(const Scenario& s, const CheckRunner& checks, double cut_at, RunResult& result) {
  result.checks =
      checks.results({result.overruns, static_cast<double>(result.sensor_frames_lost), result.controller_stopped_at,
                      result.longest_sensor_gap, result.longest_sensor_gap_at},
                     result.cut_short);
  if (result.cut_short) skip_checks_after(s, cut_at, result.stop_cause(), result.checks);
  skip_checks_during_stall(s, result.longest_sensor_gap_at, result.checks);
  result.sweep = checks.sweep_steps(result.checks);
}

RunResult run_on(const Scenario& s, const RunSetup& setup, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::unique_ptr<RunTarget> target = make_target(s, setup, options);
  RunResult result;
  result.started_at = epoch_now();
  const common::Encoding encoding = options.compress ? common::Encoding::gzip : common::Encoding::plain;
  result.frames_file = recorded_name(frames_log_name, options.compress);
  result.signals_file = recorded_name(signals_csv_name, options.compress);
  protocol::LogWriter log(options.out_dir + "/" + result.frames_file, "vcan0", result.started_at, encoding);
  TraceOutputs outputs(s, options.out_dir + "/" + result.signals_file, encoding, default_checks(s));
  bool killed = false;
  auto last_progress = wall_start;
  Recorder recorder(s, setup.rig.settings.period, setup.controller_model, target->bus(), log, result, outputs,
                    target->answers_lockstep(), [&](double now) {
                      if (!killed && s.kill_controller_at >= 0.0 && now >= s.kill_controller_at) {
                        killed = true;
                        target->kill_controller(now, result);
                      }
                      // The wall clock is read every 256 periods: an in-process period costs less than reading it.
                      if (recorder.rows() % 256 == 0)
                        result.wall_clock.emplace_back(
                            now, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
                      if (options.progress && recorder.rows() % 256 == 0 &&
                          std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
                        last_progress = std::chrono::steady_clock::now();
                        spdlog::info("{}: {:.1f} of {:.1f} s emulated, {:.1f} s wall; {}", s.name, now, s.duration,
                                     std::chrono::duration<double>(last_progress - wall_start).count(),
                                     outputs.checks.so_far(now));
                      }
                    });
  target->start(result);
  // A run cut short (interrupted, a process ended, an error) stops the controller first and records the rig for
  // safe_state_tail more, in emulated time (and at most a second more of wall time when its frames stop coming).
  double cut_at = -1.0;
  bool told_controller_gone = false;
  const auto note_output_failure = [&] { // a full disk stops the run
    const std::string& failed = !log.error().empty() ? log.error() : outputs.signals.error();
    if (failed.empty() || result.output_failed) return;
    result.output_failed = true;
    if (result.error.empty()) result.error = failed;
  };
  auto tail_deadline = std::chrono::steady_clock::time_point::max();
  while (!recorder.finished()) {
    if (cut_at < 0.0 && (interrupt_signal() != 0 || !result.error.empty())) {
      cut_at = recorder.now();
      result.cut_short = true;
      result.cut_at = cut_at;
      result.interrupted_by = interrupt_signal();
      if (result.interrupted_by != 0)
        spdlog::warn("{}: {} at t = {:.3f} s: stopping the controller, recording the rig's safe state", s.name,
                     strsignal(result.interrupted_by), cut_at);
      recorder.stop_commands();
      target->stop_controller(cut_at, result);
      tail_deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                             std::chrono::duration<double>(safe_state_tail + 1.0));
    }
    if (cut_at >= 0.0 &&
        (recorder.now() >= cut_at + safe_state_tail || std::chrono::steady_clock::now() > tail_deadline))
      break;
    if (!told_controller_gone && result.controller_stopped_at >= 0.0) {
      told_controller_gone = true;
      recorder.controller_gone();
    }
    const std::optional<protocol::CanFrame> frame = target->next_frame(recorder.now(), result);
    if (frame) recorder.on_frame(*frame);
    else if (cut_at >= 0.0 || result.error.empty()) break; // the end, or the tail's frames stopped coming
    note_output_failure();
  }
  target->finish(recorder, result);
  note_what_was_not_reached(s, recorder.finished(), recorder.now(), cut_at, result);
  recorder.finish_rows();
  log.close();
  outputs.signals.close();
  note_output_failure();
  if (result.output_failed)
    spdlog::error("{}: {} (what was recorded before it is kept, named .partial); the run stopped", s.name,
                  result.error);
  judge_checks(s, outputs.checks, cut_at, result);
  result.report_trace = std::move(outputs.report);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

} // namespace

emulator::RigDescription describe_rig(const Scenario& s, const model::Plant& rig_plant) {
  emulator::RigDescription rig;
  rig.plant_path = s.plant_path;
  emulator::RigSettings& settings = rig.settings;
  settings.test_mode = true;
  settings.seed = s.seed;
  settings.conditions.sensor.position_noise = s.position_noise;
  settings.conditions.sensor.pressure_noise = s.pressure_noise;
  // The plant file's effects are the rig's own; the scenario's hidden effects are set over them.
  emulator::apply_effects(emulator::plant_effects(s.plant_path), settings.conditions);
  emulator::apply_effects(s.effects, settings.conditions);
  const std::optional<double> rest = rig_plant.rest_pressure(s.initial_position);
  if (!rest)
    throw std::runtime_error(s.file + ": initial_position " + emulator::exact_text(s.initial_position) +
                             " m: the plant " + s.plant_path + " rests there at no pressure of its maps' range");
  rig.initial_pressure = *rest;
  return rig;
}

std::string recorded_name(const std::string& name, bool compressed) { return compressed ? name + ".gz" : name; }

std::string recorded_path(const std::string& folder, const std::string& name) {
  const std::string plain = folder + "/" + name, compressed = plain + ".gz";
  std::error_code error;
  return !fs::exists(plain, error) && fs::exists(compressed, error) ? compressed : plain;
}

double epoch_now() {
  const auto since = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<double>(std::chrono::duration_cast<std::chrono::microseconds>(since).count()) * 1e-6;
}

RunResult run_scenario(const Scenario& s, const RunOptions& options) {
  if (s.target == Target::rig && !options.rig_allowed)
    throw std::runtime_error(s.file + ": target is a rig: run with --rig to drive real hardware");
  if (s.target != Target::emulator && !options.bus.empty())
    throw std::runtime_error(s.file + ": a rig brings its own bus (rig_transport) and inproc has its own; --bus is "
                                      "for the emulator");
  const RunSetup setup = prepare(s);
  check_output_room(options.out_dir, s.duration / setup.rig.settings.period);
  return run_on(s, setup, options);
}

void check_output_room(const std::string& out_dir, double periods) {
  std::error_code error;
  // A run's files take about 460 bytes per sensor period, the report included (paper_fig7: 10,000 periods, 4.6 MB).
  const double needed = periods * output_bytes_per_period + output_reserve_bytes;
  const fs::space_info space = fs::space(out_dir, error);
  if (!error && static_cast<double>(space.available) < needed)
    throw std::runtime_error(fmt::format("{}: {:.1f} MB free, the run needs about {:.1f} MB", out_dir,
                                         static_cast<double>(space.available) / 1e6, needed / 1e6));
}

} // namespace pta::harness
