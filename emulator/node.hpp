#pragma once
// The rig as a node on the bus: takes frames in, steps one period and sends the sensor frames, and knows which answers
// a lockstep period waits for. pta-emulator runs it in its real-time and lockstep loops; the harness's inproc target
// runs the same node in its own thread, beside controller::ControllerNode.

#include "emulator/rig.hpp"
#include "protocol/transport.hpp"

#include <chrono>
#include <cstdint>

namespace pta::emulator {

class RigNode {
public:
  /// `with_harness`: in lockstep a period also waits for the harness's answer (TestControl lockstep_answer).
  RigNode(const Rig& rig, RigState& state, protocol::Transport& bus, bool with_harness);

  /// Every frame waiting on the bus, without blocking.
  void receive_pending();
  /// At most one frame, waiting up to `timeout` for it.
  void receive(std::chrono::nanoseconds timeout);
  /// Integrates one period and sends its sensor frames; the lockstep answers count from here.
  void step();
  /// The rig's heartbeat; at a lockstep start also the roll call that a controller which announced itself before this
  /// node joined answers.
  void send_heartbeat();
  /// Whether the controller (and the harness, if it takes part) is on the bus: the first sensor frame may go out.
  [[nodiscard]] bool everyone_present() const;
  /// Whether every participant answered the last step's sensor frames. Answers are counted, not matched by counter:
  /// a corrupted frame (a fault) may carry any counter; a dropped one reaches nobody, and nobody answers it.
  [[nodiscard]] bool answered() const;

  [[nodiscard]] const RigState& state() const { return state_; }

private:
  const Rig& rig_;
  RigState& state_;
  protocol::Transport& bus_;
  bool with_harness_;
  int sent_ = 0; ///< sensor frames of the last step
  std::uint64_t commands_before_ = 0, answers_before_ = 0;
};

} // namespace pta::emulator
