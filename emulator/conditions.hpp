#pragma once
// Every effect and fault a rig may have beyond its plant file, declared once, one row each in `declarations`: its
// name (a plant file's effect, a scenario's emulator.effects and injections, `pta-emulator --effect`, and TestInject's
// InjectKind where pta.dbc's value table names it), unit, physical range, "off" value, what it is, where it lives in
// RigConditions, how the diagnosis searches for it and at what magnitudes its tests hide it. The emulator, the plant
// file and scenario readers, the diagnosis's candidates, their tests (pta-test-candidates lists them) and
// docs/diagnosis.md's table take it from here. Adding a candidate: its row, its field (model::Effects, or
// RigConditions for the valve's and the sensors' chains) and its physics.

#include "model/effects.hpp"
#include "model/quantities.hpp"
#include "protocol/codec.hpp"

#include <array>
#include <span>
#include <string>
#include <string_view>

namespace pta::emulator {

struct SensorSettings {
  double position_noise = 0.0;    ///< m, standard deviation
  double pressure_noise = 0.0;    ///< Pa, standard deviation
  double position_offset = 0.0;   ///< m
  double pressure_offset = 0.0;   ///< Pa
  double position_lag = 0.0;      ///< s: time constant of the position reading (first order, per period)
  double pressure_lag = 0.0;      ///< s: time constant of the pressure reading
  double position_backlash = 0.0; ///< m: backlash of the position reading after its lag (model::play_step)
  int delay_periods = 0;          ///< samples the reading lags behind the plant (< 64)
  bool operator==(const SensorSettings&) const = default;
};

/// Faults, test mode only. A supply pressure drop and a leak act on the physics (model::Effects).
struct Faults {
  double drop_probability = 0.0;      ///< of each sensor frame
  double duplicate_probability = 0.0; ///< of each sensor frame
  double corrupt_probability = 0.0;   ///< of each sensor frame: one data byte flipped
  bool sensor_stuck = false;          ///< the sensor repeats its last reading
  double dropout_start = -1.0;        ///< s: no sensor frames from then ...
  double dropout_duration = 0.0;      ///< s: ... for this long
  bool operator==(const Faults&) const = default;
};

/// What test frames may change while the emulator runs; starts from RigSettings, lives in RigState.
struct RigConditions {
  SensorSettings sensor;
  model::Effects effects;
  double valve_delay = 0.0; ///< s from command to spool (valve and tube); hidden effect; below 255 periods
  double spool_lag = 0.0;   ///< s: time constant of the spool following the delayed command (first order, per period)
  Faults faults;
  bool operator==(const RigConditions&) const = default;
};

/// TestInject kinds: which fault or effect the parameter sets (pta.dbc's value table of InjectKind).
using protocol::InjectKind;

/// A row of `declarations`: the quantity, and where it lives.
struct Declaration {
  model::Quantity quantity;
  double& (*field)(RigConditions&) = nullptr; ///< nullptr: sensor_stuck, a flag
  bool injection_only = false;                ///< a fault of a moment (from its injection on), never a condition
};

template <auto member>
constexpr double& effect(RigConditions& c) {
  return c.effects.*member;
}
template <auto member>
constexpr double& friction(RigConditions& c) {
  return c.effects.friction.*member;
}
template <auto member>
constexpr double& fault(RigConditions& c) {
  return c.faults.*member;
}
template <auto member>
constexpr double& sensor(RigConditions& c) {
  return c.sensor.*member;
}
template <auto member>
constexpr double& chain(RigConditions& c) {
  return c.*member;
}

using model::Acts;
using model::Effects;
using model::Friction;
inline constexpr Declaration declarations[] = {
    // What a rig may have beyond the plant file: the load, the chamber, the gas, the valve, the supply, the sensors.
    {.quantity = {.name = "coulomb_friction",
                  .unit = "N",
                  .lowest = 0.0,
                  .highest = 5000.0,
                  .acts = Acts::load,
                  .doc = "F_c: friction against the motion",
                  .search = {.lower = 0.0,
                             .upper = 300.0,
                             .signature =
                                 "mechanical equation error follows the sign of the velocity; moves stop short",
                             .excited_by = "moves in both directions",
                             .tested = {.lowest = 20.0, .highest = 60.0}}},
     .field = friction<&Friction::coulomb>},
    {.quantity = {.name = "stribeck_friction",
                  .unit = "N",
                  .lowest = 0.0,
                  .highest = 5000.0,
                  .acts = Acts::load,
                  .doc = "F_s: extra breakaway friction near rest",
                  .search = {.lower = 0.0,
                             .upper = 300.0,
                             .refines = "coulomb_friction",
                             .signature = "extra force at breakaway, near zero velocity",
                             .excited_by = "starts from rest"}},
     .field = friction<&Friction::stribeck>},
    {.quantity = {.name = "stribeck_velocity",
                  .unit = "m/s",
                  .lowest = 1e-6,
                  .highest = 1.0,
                  .nominal = 1e-3,
                  .acts = Acts::load,
                  .doc = "v_s: how fast the breakaway friction fades"},
     .field = friction<&Friction::stribeck_velocity>},
    {.quantity = {.name = "mass_error",
                  .lowest = -0.9,
                  .highest = 10.0,
                  .acts = Acts::load,
                  .doc = "the true m1 is m1 (1 + error): a heavier or lighter load",
                  .search = {.lower = -0.7,
                             .upper = 1.0,
                             .signature = "rest travel shifted by the weight; acceleration error in proportion to z''",
                             .excited_by = "holds and fast moves",
                             .tested = {.lowest = 0.2, .highest = 0.6, .either_sign = true}}},
     .field = effect<&Effects::mass_error>},
    {.quantity = {.name = "stiffness_error",
                  .lowest = -0.9,
                  .highest = 10.0,
                  .acts = Acts::load,
                  .doc = "the true k1 is k1 (1 + error)",
                  .search = {.lower = -0.5,
                             .upper = 0.5,
                             .signature = "mechanical equation error proportional to the travel",
                             .excited_by = "holds at several travels",
                             .tested = {.lowest = 0.05, .highest = 0.15, .either_sign = true}}},
     .field = effect<&Effects::stiffness_error>},
    {.quantity = {.name = "damping_error",
                  .lowest = -1.0,
                  .highest = 10.0,
                  .acts = Acts::load,
                  .doc = "the true d1 is d1 (1 + error)",
                  .search = {.lower = -0.8,
                             .upper = 2.0,
                             .signature = "mechanical equation error proportional to the velocity",
                             .excited_by = "moves at several speeds",
                             .tested = {.lowest = 0.4, .highest = 0.8, .either_sign = true}}},
     .field = effect<&Effects::damping_error>},
    {.quantity = {.name = "force_gain",
                  .lowest = 0.1,
                  .highest = 10.0,
                  .nominal = 1.0,
                  .acts = Acts::chamber,
                  .doc = "the true force is gain F(z, p): a scale of the force map",
                  .search = {.lower = 0.5,
                             .upper = 1.5,
                             .signature = "mechanical equation error proportional to the PTA force",
                             .excited_by = "holds at several pressures",
                             .tested = {.lowest = 0.05, .highest = 0.12, .either_sign = true}}},
     .field = effect<&Effects::force_gain>},
    {.quantity =
         {.name = "volume_error",
          .lowest = -0.9,
          .highest = 10.0,
          .acts = Acts::chamber,
          .doc = "the true volume map is V(z, p) (1 + error)",
          .search = {.lower = -0.4,
                     .upper = 0.6,
                     .signature =
                         "pressure rate wrong in proportion to the volume, and to the volume's change with travel",
                     .excited_by = "fills and vents over the travel",
                     .tested = {.lowest = 0.10, .highest = 0.30, .either_sign = true}}},
     .field = effect<&Effects::volume_error>},
    {.quantity = {.name = "dead_volume",
                  .unit = "m^3",
                  .lowest = 0.0,
                  .highest = 0.01,
                  .acts = Acts::chamber,
                  .doc = "hoses and fittings added to the chamber volume",
                  .search = {.lower = 0.0,
                             .upper = 1e-3,
                             .signature = "pressure rate wrong most where the chamber is small",
                             .excited_by = "fills and vents at short travel",
                             .tested = {.lowest = 2e-4, .highest = 6e-4}}},
     .field = effect<&Effects::dead_volume>},
    {.quantity = {.name = "polytropic_exponent",
                  .lowest = 1.0,
                  .highest = 1.67,
                  .acts = Acts::gas,
                  .doc = "the true chi; 0 keeps the plant file's",
                  .search = {.lower = 1.0,
                             .upper = 1.4,
                             .signature = "pressure rate wrong in proportion to the flow",
                             .excited_by = "fast fills and vents",
                             .tested = {.lowest = 1.30, .highest = 1.40}}},
     .field = effect<&Effects::polytropic_exponent>},
    {.quantity = {.name = "temperature_offset",
                  .unit = "K",
                  .lowest = -200.0,
                  .highest = 500.0,
                  .acts = Acts::gas,
                  .doc = "the true gas temperature is T + offset",
                  .search = {.lower = -40.0,
                             .upper = 60.0,
                             .signature = "pressure rate wrong in proportion to the flow, not to the travel's rate",
                             .excited_by = "fills and vents",
                             .tested = {.lowest = 15.0, .highest = 40.0, .either_sign = true}}},
     .field = effect<&Effects::temperature_offset>},
    {.quantity = {.name = "heat_time_constant",
                  .unit = "s",
                  .lowest = 1e-3,
                  .highest = 1e4,
                  .acts = Acts::gas,
                  .doc = "adiabatic gas exchanging heat with the wall in this time; 0: polytropic",
                  .search = {.lower = 0.02,
                             .upper = 30.0,
                             .logarithmic = true,
                             .signature = "pressure relaxes for seconds after a fast fill or vent",
                             .excited_by = "fast fills or vents followed by holds",
                             .tested = {.lowest = 0.5, .highest = 3.0}}},
     .field = effect<&Effects::heat_time_constant>},
    {.quantity = {.name = "leak_conductance",
                  .unit = "m^3/(s Pa)",
                  .lowest = 0.0,
                  .highest = 1e-7,
                  .acts = Acts::chamber,
                  .doc = "an orifice from the chamber to ambient",
                  .search = {.lower = 0.0,
                             .upper = 5e-9,
                             .signature = "pressure falls while the valve is closed above ambient",
                             .excited_by = "holds at pressure",
                             .tested = {.lowest = 1e-10, .highest = 4e-10}}},
     .field = effect<&Effects::leak_conductance>},
    {.quantity = {.name = "inflow_conductance_error",
                  .lowest = -0.99,
                  .highest = 10.0,
                  .acts = Acts::valve,
                  .doc = "the true C(v > 0) is C(v) (1 + error)",
                  .search = {.lower = -0.6,
                             .upper = 0.6,
                             .signature = "pressure error only while filling",
                             .excited_by = "filling",
                             .tested = {.lowest = 0.10, .highest = 0.30, .either_sign = true}}},
     .field = effect<&Effects::inflow_conductance_error>},
    {.quantity = {.name = "exhaust_conductance_error",
                  .lowest = -0.99,
                  .highest = 10.0,
                  .acts = Acts::valve,
                  .doc = "the true C(v < 0) is C(v) (1 + error)",
                  .search = {.lower = -0.6,
                             .upper = 0.6,
                             .signature = "pressure error only while venting",
                             .excited_by = "venting",
                             .tested = {.lowest = 0.10, .highest = 0.30, .either_sign = true}}},
     .field = effect<&Effects::exhaust_conductance_error>},
    {.quantity = {.name = "valve_dead_band",
                  .lowest = 0.0,
                  .highest = 0.99,
                  .acts = Acts::valve,
                  .doc = "|v| below which the spool passes no air",
                  .search = {.lower = 0.0,
                             .upper = 0.4,
                             .signature = "no flow at small valve commands",
                             .excited_by = "small valve commands (fine corrections, slow moves)",
                             .tested = {.lowest = 0.03, .highest = 0.10}}},
     .field = effect<&Effects::valve_dead_band>},
    {.quantity = {.name = "valve_delay",
                  .unit = "s",
                  .lowest = 0.0,
                  .highest = 0.25,
                  .acts = Acts::valve,
                  .doc = "dead time from command to spool (valve and tube)",
                  .search = {.lower = 0.0,
                             .upper = 0.08,
                             .signature = "pressure error proportional to its rate; residual lags the input",
                             .excited_by = "fast changes of the valve command",
                             .tested = {.lowest = 0.004, .highest = 0.020}}},
     .field = chain<&RigConditions::valve_delay>},
    {.quantity = {.name = "spool_lag",
                  .unit = "s",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::valve,
                  .doc = "time constant of the spool following its command",
                  .search = {.lower = 0.0,
                             .upper = 0.05,
                             .signature = "pressure responds to a valve step smoothly, not at once",
                             .excited_by = "steps of the valve command",
                             .tested = {.lowest = 0.005, .highest = 0.020}}},
     .field = chain<&RigConditions::spool_lag>},
    {.quantity = {.name = "supply_pressure_offset",
                  .unit = "Pa",
                  .lowest = -1e6,
                  .highest = 1e6,
                  .acts = Acts::supply,
                  .doc = "the true p_s is p_s + offset",
                  .search = {.lower = -5e4,
                             .upper = 5e4,
                             .signature = "filling rate wrong, most near the supply pressure",
                             .excited_by = "fills to high pressure",
                             .tested = {.lowest = 1e4, .highest = 3e4, .either_sign = true}}},
     .field = effect<&Effects::supply_pressure_offset>},
    {.quantity = {.name = "supply_droop",
                  .lowest = 0.0,
                  .highest = 0.99,
                  .acts = Acts::supply,
                  .doc = "relative drop of p_s at full inflow: p_s (1 - droop v)",
                  .search = {.lower = 0.0,
                             .upper = 0.6,
                             .signature = "pressure error only while filling, growing with the opening",
                             .excited_by = "filling at large openings",
                             .tested = {.lowest = 0.10, .highest = 0.30}}},
     .field = effect<&Effects::supply_droop>},
    {.quantity = {.name = "supply_loss",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::supply,
                  .doc = "relative p_s lost at any opening: a failing supply",
                  .fault = true},
     .field = effect<&Effects::supply_loss>},
    {.quantity = {.name = "position_offset",
                  .unit = "m",
                  .lowest = -0.01,
                  .highest = 0.01,
                  .acts = Acts::sensor,
                  .doc = "added to the position reading",
                  .search = {.lower = -5e-3,
                             .upper = 5e-3,
                             .signature = "constant travel residual at rest",
                             .excited_by = "any recording",
                             .tested = {.lowest = 2e-4, .highest = 1e-3, .either_sign = true}}},
     .field = sensor<&SensorSettings::position_offset>},
    {.quantity = {.name = "pressure_offset",
                  .unit = "Pa",
                  .lowest = -1e5,
                  .highest = 1e5,
                  .acts = Acts::sensor,
                  .doc = "added to the pressure reading",
                  .search = {.lower = -1e4,
                             .upper = 1e4,
                             .signature = "constant pressure residual at rest",
                             .excited_by = "any recording",
                             .tested = {.lowest = 500.0, .highest = 2000.0, .either_sign = true}}},
     .field = sensor<&SensorSettings::pressure_offset>},
    {.quantity = {.name = "position_sensor_lag",
                  .unit = "s",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::sensor,
                  .doc = "time constant of the position reading",
                  .search = {.lower = 0.0,
                             .upper = 0.05,
                             .signature = "travel residual proportional to the velocity",
                             .excited_by = "fast moves",
                             .tested = {.lowest = 0.005, .highest = 0.020}}},
     .field = sensor<&SensorSettings::position_lag>},
    {.quantity = {.name = "position_sensor_backlash",
                  .unit = "m",
                  .lowest = 0.0,
                  .highest = 0.01,
                  .acts = Acts::sensor,
                  .doc = "play of the position reading: it moves only once the travel is half of it away",
                  .search = {.lower = 0.0,
                             .upper = 2e-4,
                             .signature = "travel residual at reversals, the reading flat while the travel turns",
                             .excited_by = "moves in both directions",
                             .tested = {.lowest = 1e-5, .highest = 6e-5}}},
     .field = sensor<&SensorSettings::position_backlash>},
    {.quantity =
         {.name = "pressure_sensor_lag",
          .unit = "s",
          .lowest = 0.0,
          .highest = 1.0,
          .acts = Acts::sensor,
          .doc = "time constant of the pressure reading",
          .search = {.lower = 0.0,
                     .upper = 0.05,
                     .signature = "pressure residual proportional to the pressure's rate, the travel unaffected",
                     .excited_by = "fast fills and vents",
                     .tested = {.lowest = 0.005, .highest = 0.020}}},
     .field = sensor<&SensorSettings::pressure_lag>},
    // Test-mode faults of the emulator: never a property of the rig.
    {.quantity = {.name = "drop_probability",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::sensor,
                  .doc = "of each sensor frame being lost",
                  .fault = true},
     .field = fault<&Faults::drop_probability>},
    {.quantity = {.name = "duplicate_probability",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::sensor,
                  .doc = "of each sensor frame being sent twice",
                  .fault = true},
     .field = fault<&Faults::duplicate_probability>},
    {.quantity = {.name = "corrupt_probability",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::sensor,
                  .doc = "of each sensor frame having one data byte flipped",
                  .fault = true},
     .field = fault<&Faults::corrupt_probability>},
    {.quantity = {.name = "sensor_dropout",
                  .unit = "s",
                  .lowest = 0.0,
                  .highest = 3600.0,
                  .acts = Acts::sensor,
                  .doc = "no sensor frames for this long from the injection on",
                  .fault = true},
     .field = fault<&Faults::dropout_duration>,
     .injection_only = true},
    {.quantity = {.name = "sensor_stuck",
                  .lowest = 0.0,
                  .highest = 1.0,
                  .acts = Acts::sensor,
                  .doc = "1: the sensor repeats its last reading",
                  .fault = true},
     .field = nullptr,
     .injection_only = true},
};

/// One fault or effect as the emulator takes it: its name as a condition (a scenario's emulator.effects,
/// `pta-emulator --effect NAME=VALUE`), its name and kind as an injection (a scenario's injections, TestInject), and
/// where it lives in RigConditions, all from its declaration.
struct Condition {
  std::string_view name;                      ///< as a condition; empty: injection only
  std::string_view inject_name;               ///< as an injection; empty: a condition only
  InjectKind kind = InjectKind::none;         ///< none: a condition only
  double& (*field)(RigConditions&) = nullptr; ///< nullptr: sensor_stuck, a flag
  const model::Quantity* declaration = nullptr;
  /// SI; empty: relative or a pure number.
  [[nodiscard]] std::string_view unit() const { return declaration->unit; }
  /// What a TestInject with InjectEnable 0 sets: the declaration's "off" value.
  [[nodiscard]] double disabled() const { return declaration->nominal; }
  /// A test-mode fault, never a property of the rig (not in a plant file's effects).
  [[nodiscard]] bool fault() const { return declaration->fault; }
  /// The values with physical sense, [lowest, highest], besides the off value: plant files, scenarios and TestInject
  /// frames outside it are refused (a stiffness error of -3e38 would break the physics, not emulate a rig).
  [[nodiscard]] bool allows(double value) const {
    return value == disabled() || (value >= declaration->lowest && value <= declaration->highest); // NaN: neither
  }
  /// "[lowest, highest] unit", for messages.
  [[nodiscard]] std::string range_text() const;
};

namespace detail {
/// pta.dbc's InjectKind of that name; none when its value table has no such name.
constexpr InjectKind inject_kind_named(std::string_view name) {
  for (const protocol::ValueName& v : protocol::inject_kind_values)
    if (v.raw != 0 && name == v.name) return static_cast<InjectKind>(v.raw);
  return InjectKind::none;
}
/// The condition of a row; conditions are built at compile time, where a throw is a build error.
constexpr Condition condition_of(const Declaration& d) {
  const model::Quantity& q = d.quantity;
  const InjectKind kind = inject_kind_named(q.name);
  if (d.injection_only && kind == InjectKind::none)
    throw "emulator::declarations: an injection-only fault needs its InjectKind in pta.dbc";
  if (d.field != nullptr) {
    RigConditions defaults{};
    if (d.field(defaults) != q.nominal) throw "emulator::declarations: the off value is not the field's default";
  }
  if (!(q.lowest <= q.highest)) throw "emulator::declarations: lowest above highest";
  return {d.injection_only ? std::string_view{} : q.name, kind == InjectKind::none ? std::string_view{} : q.name, kind,
          d.field, &q};
}
} // namespace detail

inline constexpr auto condition_table = [] {
  std::array<Condition, std::size(declarations)> out{};
  for (size_t i = 0; i < out.size(); ++i) out[i] = detail::condition_of(declarations[i]);
  return out;
}();

[[nodiscard]] constexpr std::span<const Condition> conditions() { return condition_table; }
/// The entry of that condition name, or nullptr.
[[nodiscard]] const Condition* condition_named(std::string_view name);
/// The entry of that injection name (a scenario's injections[].kind), or nullptr.
[[nodiscard]] const Condition* injection_named(std::string_view name);
/// The condition names, for messages.
[[nodiscard]] std::string condition_list();

} // namespace pta::emulator
