#include "controller/file/controller_file.hpp"

#include "common/text_digits.hpp"
#include "emulator/plant_effects.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <string_view>

namespace pta::file {
namespace {

controller::AntiWindup read_anti_windup(YamlMap& map) {
  controller::AntiWindup out;
  const std::string mode = map.text("mode");
  if (mode == "none") out.mode = controller::AntiWindupMode::none;
  else if (mode == "conditional") out.mode = controller::AntiWindupMode::conditional;
  else if (mode == "back_calculation") out.mode = controller::AntiWindupMode::back_calculation;
  else map.fail("mode", "must be none, conditional or back_calculation (got '" + mode + "')");
  if (out.mode == controller::AntiWindupMode::back_calculation) out.tracking_time = map.positive("tracking_time");
  map.finish();
  return out;
}

controller::SafetyLimits read_limits(YamlMap& map, double control_period) {
  controller::SafetyLimits out;
  out.p_rel_max = map.positive("p_rel_max");
  std::tie(out.z_min, out.z_max) = map.interval("travel");
  out.sensor_timeout = map.number("sensor_timeout");
  if (!(out.sensor_timeout >= control_period))
    map.fail("sensor_timeout", "must be at least control_period (" + show_number(control_period) + " s)");
  out.timeout_valve = map.within("timeout_valve", -1.0, 1.0);
  out.emergency_valve = map.within("emergency_valve", -1.0, 1.0);
  if (map.has("sensor_z_range")) std::tie(out.sensor_z_min, out.sensor_z_max) = map.interval("sensor_z_range");
  if (map.has("sensor_p_rel_range"))
    std::tie(out.sensor_p_rel_min, out.sensor_p_rel_max) = map.interval("sensor_p_rel_range");
  if (map.has("integrator_pressure_limit")) out.integrator_pressure_limit = map.positive("integrator_pressure_limit");
  map.finish();
  return out;
}

constexpr std::string_view compensable[] = {
    "mass_error",
    "stiffness_error",
    "damping_error",
    "force_gain",
    "volume_error",
    "dead_volume",
    "polytropic_exponent",
    "temperature_offset",
    "heat_time_constant",
    "coulomb_friction",
    "stribeck_friction",
    "leak_conductance",
    "inflow_conductance_error",
    "exhaust_conductance_error",
    "valve_dead_band",
    "supply_pressure_offset",
    "supply_droop",
    "valve_delay",
    "spool_lag",
    "position_offset",
    "pressure_offset",
    "position_sensor_lag",
    "pressure_sensor_lag",
};

std::string compensable_list() {
  std::string out;
  for (const std::string_view name : compensable) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

/// `compensate`: the effects of the model's plant file named there (or `all` of those the controller can compensate)
/// set in the controller's compensation; the others stay off.
void read_compensation(YamlMap& root, ControllerFile& out) {
  if (!root.has("compensate")) return;
  const std::vector<std::string> asked = root.texts("compensate");
  const std::map<std::string, double> effects = emulator::plant_effects(out.model_path);
  std::map<std::string, double> chosen;
  const auto choose = [&](const std::string& name) {
    chosen[name] = effects.at(name);
    // The breakaway's speed is part of its law.
    if (name == "stribeck_friction" && effects.contains("stribeck_velocity"))
      chosen["stribeck_velocity"] = effects.at("stribeck_velocity");
  };
  if (asked == std::vector<std::string>{"all"}) {
    for (const auto& [name, value] : effects)
      if (is_compensable(name)) choose(name);
      else if (name != "stribeck_velocity")
        out.warnings.push_back(root.path_of("compensate") + ": all leaves " + name + " of " + out.model_path +
                               " alone: the controller cannot compensate it (docs/compensation.md)");
  } else {
    for (const std::string& name : asked) {
      if (!is_compensable(name))
        root.fail("compensate",
                  name +
                      (emulator::condition_named(name)
                           ? " is an effect the controller cannot compensate (docs/compensation.md says why)"
                           : " is no effect") +
                      "; it compensates " + compensable_list() + ", or all");
      if (!effects.contains(name))
        root.fail("compensate",
                  name + ": the model's plant file " + out.model_path + " has no such effect in its effects section");
      choose(name);
    }
  }
  emulator::RigConditions conditions;
  emulator::apply_effects(chosen, conditions);
  out.settings.compensation = {.effects = conditions.effects,
                               .position_offset = conditions.sensor.position_offset,
                               .pressure_offset = conditions.sensor.pressure_offset,
                               .valve_delay = conditions.valve_delay,
                               .spool_lag = conditions.spool_lag,
                               .position_sensor_lag = conditions.sensor.position_lag,
                               .pressure_sensor_lag = conditions.sensor.pressure_lag};
}

ControllerFile read_controller(YamlMap& root, const std::string& folder) {
  ControllerFile out;
  const std::filesystem::path model = root.text("model");
  out.model_path = (model.is_absolute() ? model : std::filesystem::path(folder) / model).lexically_normal().string();
  if (!std::filesystem::is_regular_file(out.model_path)) root.fail("model", "no plant file at " + out.model_path);
  controller::ControllerSettings& s = out.settings;
  s.control_period = root.within("control_period", 1e-5, 0.1);
  YamlMap gains = root.map("gains");
  s.gains.pressure = gains.not_negative("pressure");
  s.gains.integral = gains.not_negative("integral");
  gains.finish();
  YamlMap anti_windup = root.map("anti_windup");
  s.anti_windup = read_anti_windup(anti_windup);
  if (s.anti_windup.mode == controller::AntiWindupMode::back_calculation &&
      !(s.gains.pressure > 0.0 && s.gains.integral > 0.0))
    anti_windup.fail("mode", "back_calculation needs positive gains.pressure and gains.integral");
  s.feasibility_threshold = root.within("feasibility_threshold", 0.01, 1.0, 0.8);
  YamlMap limits = root.map("limits");
  s.limits = read_limits(limits, s.control_period);
  read_compensation(root, out);
  root.finish();
  return out;
}

} // namespace

ControllerFile load_controller(const std::string& path) {
  YamlMap root = YamlMap::load_file(path);
  return read_controller(root, std::filesystem::path(path).parent_path().string());
}

bool is_compensable(std::string_view effect) { return std::ranges::find(compensable, effect) != std::end(compensable); }

std::string controller_text(const controller::ControllerSettings& s, const std::string& model,
                            const std::vector<std::string>& compensate, const std::string& comment) {
  using common::exact_text;
  const auto pair = [](double a, double b) { return "[" + exact_text(a) + ", " + exact_text(b) + "]"; };
  const controller::SafetyLimits& l = s.limits;
  const controller::AntiWindup& a = s.anti_windup;
  std::string out = "# " + comment + "\n";
  // A path in double quotes, as YAML escapes within them.
  out += "model: \"";
  for (const char c : model) out += c == '"' || c == '\\' ? std::string{'\\', c} : std::string{c};
  out += "\"\ncontrol_period: " + exact_text(s.control_period) + "  # s\n";
  out += "gains:\n  pressure: " + exact_text(s.gains.pressure) +
         "  # kg/(s Pa)\n  integral: " + exact_text(s.gains.integral) + "  # Pa/(m s)\n";
  out += "anti_windup:\n  mode: ";
  out += a.mode == controller::AntiWindupMode::none ? "none\n"
         : a.mode == controller::AntiWindupMode::conditional
             ? "conditional\n"
             : "back_calculation\n  tracking_time: " + exact_text(a.tracking_time) + "  # s\n";
  out += "feasibility_threshold: " + exact_text(s.feasibility_threshold) + "\n";
  out += "limits:\n  p_rel_max: " + exact_text(l.p_rel_max) + "  # Pa\n  travel: " + pair(l.z_min, l.z_max) +
         "  # m\n  sensor_timeout: " + exact_text(l.sensor_timeout) +
         "  # s\n  timeout_valve: " + exact_text(l.timeout_valve) +
         "\n  emergency_valve: " + exact_text(l.emergency_valve) +
         "\n  sensor_z_range: " + pair(l.sensor_z_min, l.sensor_z_max) +
         "  # m\n  sensor_p_rel_range: " + pair(l.sensor_p_rel_min, l.sensor_p_rel_max) +
         "  # Pa\n  integrator_pressure_limit: " + exact_text(l.integrator_pressure_limit) + "  # Pa\n";
  out += "compensate: [";
  for (size_t k = 0; k < compensate.size(); ++k) out += (k > 0 ? ", " : "") + compensate[k];
  return out + "]\n";
}

ControllerFile parse_controller(const std::string& text, const std::string& name, const std::string& folder) {
  YamlMap root = YamlMap::load_text(text, name);
  return read_controller(root, folder);
}

} // namespace pta::file
