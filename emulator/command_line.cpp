#include "emulator/command_line.hpp"

#include "emulator/plant_effects.hpp"
#include "protocol/transport.hpp"

#include "common/program.hpp"

#include <cmath>
#include <optional>

namespace pta::emulator {
namespace {

/// The number `text` exactly (common::exact_number), or a ValidationError naming `option`.
double parse_exact(const std::string& option, const std::string& text) {
  const std::optional<double> value = common::exact_number(text);
  if (!value) throw CLI::ValidationError(option, "'" + text + "' is not a finite number");
  return *value;
}

/// A number option read exactly, within its range (program::within: the table of the emulator's option ranges is
/// the list of these calls).
CLI::Option* add_exact(CLI::App& app, const std::string& name, double& target, const std::string& description,
                       double low, double high, const std::string& unit) {
  return app
      .add_option_function<std::string>(
          name, [&target, name](const std::string& text) { target = parse_exact(name, text); }, description)
      ->check(program::within(low, high, unit))
      ->default_str(exact_text(target));
}

} // namespace

EmulatorOptions::EmulatorOptions(CLI::App& app) {
  RigDescription& rig = line_.rig;
  RigSettings& settings = rig.settings;
  app.add_option("plant", rig.plant_path, "plant file (YAML)")->required()->check(CLI::ExistingFile);
  auto* transport = app.add_option("--transport", line_.transport, protocol::transport_help())->capture_default_str();
  app.add_option("--serve-bus", line_.serve_bus,
                 "ADDRESS:PORT: serve the bus here (socketcand protocol, channel vcan0, port 0: any free one) instead "
                 "of joining one: half the socket hops of a separate pta-bus")
      ->excludes(transport);
  app.add_option("--port-file", line_.port_file,
                 "with --serve-bus: write the port listened on to this file once listening");
  // The ranges: a scenario's longest run (3600 s), a 0.1 ms to 100 ms period, the relative pressures a textile
  // chamber and its supply see (below vacuum is no pressure, 1 MPa ten times the paper's supply), the scenario file's
  // noise ranges.
  add_exact(app, "--duration", line_.duration, "emulated seconds to run; 0: until SIGINT/SIGTERM", 0.0, 3600.0, "s");
  add_exact(app, "--initial-pressure", rig.initial_pressure, "Pa relative: the plant starts at rest there", -1e5, 1e6,
            "Pa");
  add_exact(app, "--period", settings.period, "s between sensor frames, and the plant's step", 1e-4, 0.1, "s");
  app.add_option("--substeps", settings.substeps, "RK4 steps per period")->check(program::within(1, 1000, ""));
  add_exact(app, "--watchdog", settings.watchdog_timeout, "s without a valve command before the valve closes", 1e-3,
            10.0, "s");
  add_exact(app, "--relief-pressure", settings.relief.pressure, "Pa relative where the relief valve opens; 0: none",
            0.0, 1e6, "Pa");
  add_exact(app, "--relief-conductance", settings.relief.conductance, "m^3/(s Pa) of the open relief valve", 0.0, 1e-5,
            "m^3/(s Pa)");
  add_exact(app, "--position-noise", settings.conditions.sensor.position_noise, "m, standard deviation", 0.0, 1e-3,
            "m");
  add_exact(app, "--pressure-noise", settings.conditions.sensor.pressure_noise, "Pa, standard deviation", 0.0, 1e4,
            "Pa");
  app.add_option("--sensor-delay", settings.conditions.sensor.delay_periods, "periods the sensor lags")
      ->check(program::within(0, 63, "periods"));
  app.add_option("--seed", settings.seed, "noise and fault random seed")->check(program::within(0, 4294967295.0, ""));
  app.add_flag("--test-mode", settings.test_mode, "accept test frames (reset, faults, effects, lockstep)");
  app.add_flag("--lockstep", line_.lockstep, "step only when the controller answered each sensor frame (test mode)");
  app.add_flag("--lockstep-harness", line_.lockstep_harness, "in lockstep, also wait for the harness's answer");
  add_exact(app, "--lockstep-silence", line_.silence_limit,
            "s a lockstep participant may stay silent before the run fails", 0.01, 3600.0, "s");
  app.add_option("--effect", effects_,
                 "hidden effect or fault NAME=VALUE (test mode only), repeatable; NAME one of " + condition_list());
  app.add_option("--stats", line_.stats_path, "write wake-up latency and frame counts as JSON at exit");
  app.add_option("--busy-poll", line_.transport_options.busy_poll,
                 "s to poll the bus before blocking for a frame (socketcand or served bus): a faster lockstep where "
                 "every busy node has a core of its own, slower where they share one")
      ->check(program::within(0.0, 1.0, "s"));
}

EmulatorCommandLine EmulatorOptions::command_line() const {
  EmulatorCommandLine line = line_;
  // The plant file's own effects are the rig's; --effect is set over them.
  apply_effects(plant_effects(line.rig.plant_path), line.rig.settings.conditions);
  for (const std::string& setting : effects_) {
    const size_t equals = setting.find('=');
    if (equals == std::string::npos) throw std::invalid_argument("--effect " + setting + ": expected NAME=NUMBER");
    const std::string name = setting.substr(0, equals);
    const Condition* condition = condition_named(name);
    if (condition == nullptr) throw std::invalid_argument("--effect " + name + ": unknown; known: " + condition_list());
    condition->field(line.rig.settings.conditions) = parse_exact("--effect " + name, setting.substr(equals + 1));
  }
  if ((line.lockstep || !effects_.empty()) && !line.rig.settings.test_mode)
    throw std::invalid_argument("--lockstep and --effect need --test-mode: a rig has neither");
  return line;
}

std::vector<std::string> rig_arguments(const RigDescription& rig, const std::vector<std::string>& more) {
  const RigSettings& s = rig.settings;
  const SensorSettings& sensor = s.conditions.sensor;
  std::vector<std::string> args = {"--initial-pressure",
                                   exact_text(rig.initial_pressure),
                                   "--period",
                                   exact_text(s.period),
                                   "--substeps",
                                   std::to_string(s.substeps),
                                   "--watchdog",
                                   exact_text(s.watchdog_timeout),
                                   "--relief-pressure",
                                   exact_text(s.relief.pressure),
                                   "--relief-conductance",
                                   exact_text(s.relief.conductance),
                                   "--position-noise",
                                   exact_text(sensor.position_noise),
                                   "--pressure-noise",
                                   exact_text(sensor.pressure_noise),
                                   "--sensor-delay",
                                   std::to_string(sensor.delay_periods),
                                   "--seed",
                                   std::to_string(s.seed)};
  if (s.test_mode) args.emplace_back("--test-mode");
  RigConditions defaults, carried = s.conditions;
  carried.sensor.position_noise = carried.sensor.pressure_noise = 0.0;
  carried.sensor.delay_periods = 0;
  for (const Condition& c : conditions()) {
    if (c.name.empty()) continue;
    const double value = c.field(carried);
    if (value != c.field(defaults) || std::signbit(value) != std::signbit(c.field(defaults)))
      args.insert(args.end(), {"--effect", std::string(c.name) + "=" + exact_text(value)});
    c.field(carried) = c.field(defaults);
  }
  if (!(carried == defaults))
    throw std::invalid_argument("rig: a sensor dropout or a stuck sensor starts with an injection, not at the start");
  args.insert(args.end(), more.begin(), more.end());
  args.insert(args.end(), {"--", rig.plant_path});
  return args;
}

} // namespace pta::emulator
