#pragma once
// The rig's nodes as the emulator runs them, without I/O or clocks: the valve driver (holds the last command,
// watchdog), the sensor node (noise, quantisation, offset, delay), the plant with its hidden effects, a relief valve,
// and the test-mode faults. The process shell (emulator/main.cpp) moves frames and keeps time.

#include "emulator/conditions.hpp"
#include "model/effects.hpp"
#include "protocol/codec.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>

namespace pta::emulator {

struct RigSettings {
  double period = 1e-3;           ///< s between sensor frames, and the plant's step
  int substeps = 1;               ///< RK4 steps per period
  double watchdog_timeout = 0.05; ///< s without a valve command before the valve closes
  model::Relief relief{1.2e5, 2e-8};
  RigConditions conditions; ///< at start and after a reset
  bool test_mode = false;   ///< accept test frames (reset, inject) and apply faults
  std::uint64_t seed = 1;
  bool operator==(const RigSettings&) const = default;
};

/// Why a received frame was refused; each is counted.
enum class BadFrame : std::uint8_t {
  unknown_id,
  wrong_length,
  out_of_range,
  counter_jump,
  test_frame_refused,
  own_id_from_another_sender, ///< a Sensor, EmulatorStatus or HeartbeatRig frame the rig did not send: ignored
  count
};

struct RigState {
  RigConditions conditions;
  model::RigPhysicsState physics;
  double time = 0.0;              ///< s, emulated
  double commanded_valve = 0.0;   ///< last valve command
  double applied_valve = 0.0;     ///< what the spool does now (watchdog, delay, lag)
  double last_command_time = 0.0; ///< s
  bool watchdog_tripped = false;
  bool emergency_stop = false;
  std::uint8_t sensor_counter = 0;
  std::uint8_t last_answered_sensor = 0; ///< SensorCounterEcho of the last valve command
  std::uint64_t harness_answers = 0;     ///< lockstep answers from the harness
  bool harness_started = false;          ///< the harness sent lockstep_start
  bool controller_seen = false;          ///< a controller heartbeat arrived
  bool controller_gone = false;          ///< the harness said the controller stopped: lockstep no longer waits for it
  std::uint64_t valve_commands = 0;
  protocol::CounterCheck valve_counter;
  std::array<std::uint64_t, static_cast<size_t>(BadFrame::count)> bad_frames{};
  std::array<double, 256> valve_history{};           ///< commands of the last periods, for the valve delay
  std::array<model::PlantState, 64> state_history{}; ///< plant states of the last periods, for the sensor delay
  std::uint32_t history_index = 0;
  model::PlantState sensed;      ///< what the sensors' first-order lags hold (z and p_rel)
  double position_reading = 0.0; ///< m: the position sensor's, its play after its lag
  protocol::Sensor last_reading;
  std::mt19937_64 random;
};

/// At most two sensor frames per period (a duplicate).
struct SensorOutput {
  std::array<protocol::CanFrame, 2> frames;
  int count = 0;
};

class Rig {
public:
  Rig(const model::Plant& plant, const RigSettings& settings);

  /// The rig at rest at relative pressure p_rel (Pa), time 0.
  [[nodiscard]] RigState start(double p_rel) const;
  /// A frame from the bus; returns false when it was bad (counted in state.bad_frames).
  bool receive(RigState& state, const protocol::CanFrame& frame) const;
  /// Integrates one period, then returns the sensor frames of the new time.
  SensorOutput step(RigState& state) const;

  [[nodiscard]] const RigSettings& settings() const { return settings_; }
  /// The physics under the state's present effects.
  [[nodiscard]] model::RigPhysics physics(const RigState& state) const;

private:
  bool refuse(RigState& state, BadFrame why) const;
  void apply_test_control(RigState& state, const protocol::TestControl& control) const;
  void apply_injection(RigState& state, const protocol::TestInject& inject) const;

  const model::Plant& plant_;
  RigSettings settings_;
};

} // namespace pta::emulator
