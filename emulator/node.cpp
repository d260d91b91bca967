#include "emulator/node.hpp"

namespace pta::emulator {

RigNode::RigNode(const Rig& rig, RigState& state, protocol::Transport& bus, bool with_harness)
    : rig_(rig), state_(state), bus_(bus), with_harness_(with_harness) {}

void RigNode::receive_pending() {
  while (const auto frame = bus_.receive(std::chrono::nanoseconds(0))) (void)rig_.receive(state_, *frame);
}

void RigNode::receive(std::chrono::nanoseconds timeout) {
  if (const auto frame = bus_.receive(timeout)) (void)rig_.receive(state_, *frame);
}

void RigNode::step() {
  const SensorOutput out = rig_.step(state_);
  for (int k = 0; k < out.count; ++k) (void)bus_.send(out.frames[static_cast<size_t>(k)]);
  sent_ = out.count;
  commands_before_ = state_.valve_commands;
  answers_before_ = state_.harness_answers;
}

void RigNode::send_heartbeat() {
  protocol::HeartbeatRig beat;
  beat.rig_state =
      static_cast<double>(state_.watchdog_tripped ? protocol::RigState::watchdog_tripped : protocol::RigState::running);
  beat.rig_heartbeat_counter = static_cast<double>(static_cast<std::uint8_t>(state_.time * 10));
  protocol::CanFrame frame;
  if (protocol::encode(beat, frame)) (void)bus_.send(frame);
}

bool RigNode::everyone_present() const { return state_.controller_seen && (!with_harness_ || state_.harness_started); }

bool RigNode::answered() const {
  return sent_ == 0 || ((state_.valve_commands > commands_before_ || state_.controller_gone) &&
                        (!with_harness_ || state_.harness_answers > answers_before_));
}

} // namespace pta::emulator
