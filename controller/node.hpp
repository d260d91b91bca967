#pragma once
// The controller as a node on the rig's bus: steps once per sensor frame, answers with a valve command (sent last),
// accepts motion commands and publishes its status. pta-controller runs it as a process; the harness's inproc target
// runs the same node in its own process, on an in-process bus.

#include "controller/controller.hpp"
#include "protocol/transport.hpp"

#include <cstdint>
#include <optional>

namespace pta::controller {

class ControllerNode {
public:
  /// `test_mode`: TestControl frames (lockstep) are obeyed; without it, as against a rig, they are counted and ignored,
  /// so that no one on the bus can turn off the wall-clock sensor timeout.
  ControllerNode(const Controller& controller, protocol::Transport& bus, bool test_mode);

  /// Handles one frame from the bus; frames it cannot use are counted in bad_frames().
  void handle(const protocol::CanFrame& frame);
  /// Before the first sensor frame: tell the bus the controller is there (the emulator's lockstep waits for it).
  void announce();
  /// Whether a silence before the first sensor frame calls for announce(): not once a lockstep run started that was
  /// announced already. Its heartbeats follow the sensor counter, and one sent on a wall-clock silence could reach the
  /// bus after the first sensor frame and make the recording depend on wall time. An emulator that joins later calls
  /// the roll with its heartbeat, and handle() answers it then.
  [[nodiscard]] bool should_announce() const { return steps_ == 0 && !(lockstep_ && announced_); }
  /// The controller is stopping: the valve closed (spool at rest), the rig's watchdog then takes over. Sent once, so
  /// that the valve does not stay open for the watchdog's time after the last step.
  void close_valve();
  /// No sensor frame for `seconds`: step on the silence so that the sensor timeout acts.
  void silence(double seconds);
  /// A lockstep run started (TestControl lockstep_start): the sensor counter is the only clock, and silence is the
  /// run waiting for a participant, not a sensor timeout. The rig's valve watchdog still closes the valve when the
  /// controller stops answering.
  [[nodiscard]] bool in_lockstep() const { return lockstep_; }

  [[nodiscard]] std::uint64_t bad_frames() const { return bad_frames_; }
  /// Frames of the controller's own ids (ValveCommand, status, ...) sent by someone else: a second controller, or a
  /// client faking valve commands. Ignored and counted.
  [[nodiscard]] std::uint64_t foreign_own_id_frames() const { return foreign_own_id_frames_; }
  /// TestControl frames outside test mode: ignored and counted.
  [[nodiscard]] std::uint64_t test_frames_refused() const { return test_frames_refused_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  [[nodiscard]] std::uint64_t missed_sensor_frames() const { return missed_sensor_frames_; }
  [[nodiscard]] std::uint64_t saturated_steps() const { return saturated_steps_; }

private:
  void step(const SensorSample& sample, int periods, std::uint8_t counter = 0, double extra_time = 0.0);
  void publish(const ControllerOutput& out, std::uint8_t sensor_counter);
  void accept_move(const protocol::MotionCommand& command);
  /// A MoveFeedback with MoveAccepted 0 for `command`, sent with the next step's frames.
  void refuse_move(const protocol::MotionCommand& command, const char* why);

  const Controller& controller_;
  protocol::Transport& bus_;
  MotionPlan plan_;
  ControllerState state_;
  protocol::CounterCheck sensor_counter_;
  std::optional<protocol::MoveFeedback> pending_feedback_;
  double time_ = 0.0; ///< s, sensor time: periods counted from the sensor counter
  bool started_ = false;
  bool emergency_stop_ = false;
  bool test_mode_;
  bool lockstep_ = false;
  std::uint8_t last_sensor_counter_ = 0;
  std::uint8_t valve_counter_ = 0;
  std::uint8_t heartbeat_counter_ = 0;
  bool announced_ = false;
  std::uint64_t status_counter_ = 0;
  std::uint64_t steps_ = 0, saturated_steps_ = 0, bad_frames_ = 0, missed_sensor_frames_ = 0;
  std::uint64_t foreign_own_id_frames_ = 0, test_frames_refused_ = 0;
};

} // namespace pta::controller
