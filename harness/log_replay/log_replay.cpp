#include "harness/log_replay/log_replay.hpp"

#include "harness/run/recorder.hpp"
#include "model/file/input_file.hpp"
#include "protocol/log/frame_log.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace pta::harness {

using namespace protocol;

RecordedLog read_recorded_log(const std::string& path) {
  common::FileInput in = file::open_input(path);
  RecordedLog log;
  log.path = path;
  std::int64_t first_stamp = 0;      // us
  double last_sensor_counter = -1.0; // of the last Sensor frame read, which a recorded answer echoes
  FrameLogReader frames(in, path);
  while (const std::optional<LogEntry> entry = frames.next()) {
    const auto where = [&] { return path + ":" + std::to_string(frames.line()) + ": "; };
    if (entry->kind != FrameKind::data) continue;
    const CanFrame& frame = entry->frame;
    if (frame.id == Message<Sensor>::spec.id) {
      Sensor sensor;
      if (decode(frame, sensor) != DecodeStatus::ok)
        throw std::runtime_error(where() + "a Sensor frame that does not decode");
      last_sensor_counter = sensor.sensor_counter;
      if (log.sensor_time.empty()) first_stamp = entry->time_us;
      log.sensor_inputs.push_back(log.inputs.size());
      log.sensor_time.push_back(static_cast<double>(entry->time_us - first_stamp) * 1e-6);
      log.recorded_valve.emplace_back();
      log.inputs.push_back(frame);
    } else if (frame.id == Message<MotionCommand>::spec.id || frame.id == Message<EmergencyStop>::spec.id) {
      log.inputs.push_back(frame); // the controller judges these itself, as it did on the rig
    } else if (ValveCommand command; frame.id == Message<ValveCommand>::spec.id && !log.sensor_inputs.empty() &&
                                     decode(frame, command) == DecodeStatus::ok) {
      // The first answer to the last Sensor frame; a later one (the closing command of a controller that stopped)
      // is not what the step commanded.
      if (command.sensor_counter_echo == last_sensor_counter && !log.recorded_valve.back())
        log.recorded_valve.back() = command.spool_position;
    }
  }
  if (log.sensor_inputs.empty()) throw std::runtime_error(path + ": no Sensor frames (0x100) to replay");
  return log;
}

ReplayResult replay_log(const RecordedLog& log, Transport& bus, const PeerTurn& turn, double tolerance,
                        double answer_timeout) {
  using Clock = std::chrono::steady_clock;
  const auto timeout = std::chrono::duration<double>(answer_timeout);
  ReplayResult result;
  // The roll call: the rig's heartbeat until the controller's answers (a build announces itself on silence too).
  const auto asked = Clock::now();
  for (bool present = false; !present;) {
    HeartbeatRig beat;
    if (CanFrame frame; encode(beat, frame)) (void)bus.send(frame);
    (void)bus.send(test_control(TestCommand::lockstep_start, 0));
    turn();
    for (auto reply = bus.receive(std::chrono::milliseconds(20)); reply;
         reply = bus.receive(std::chrono::nanoseconds(0)))
      present |= reply->id == Message<HeartbeatController>::spec.id;
    if (!present && Clock::now() - asked > timeout) {
      result.error = "the controller sent no heartbeat within " + std::to_string(answer_timeout) + " s";
      return result;
    }
  }
  size_t sensor = 0;
  for (const CanFrame& input : log.inputs) {
    (void)bus.send(input);
    if (input.id != Message<Sensor>::spec.id) continue;
    Sensor sent;
    (void)decode(input, sent);
    ReplayedSample sample{log.sensor_time[sensor],
                          static_cast<int>(sent.sensor_counter),
                          sent.position,
                          sent.pressure,
                          log.recorded_valve[sensor],
                          std::nullopt};
    const auto since = Clock::now();
    while (!sample.replayed) {
      turn();
      const auto frame = bus.receive(std::chrono::milliseconds(20));
      if (ValveCommand command; frame && frame->id == Message<ValveCommand>::spec.id &&
                                decode(*frame, command) == DecodeStatus::ok &&
                                command.sensor_counter_echo == sent.sensor_counter)
        sample.replayed = command.spool_position;
      else if (!bus.error().empty()) result.error = "bus: " + bus.error();
      else if (Clock::now() - since > timeout)
        result.error = "no valve command answered sensor frame " + std::to_string(sensor + 1) +
                       " (t = " + std::to_string(sample.t) + " s) within " + std::to_string(answer_timeout) + " s";
      if (!result.error.empty()) break;
    }
    if (sample.recorded && sample.replayed) {
      ++result.compared;
      const double difference = std::abs(*sample.replayed - *sample.recorded);
      result.max_difference = std::max(result.max_difference, difference);
      if (difference > tolerance) {
        ++result.differing;
        if (!result.first_divergence) result.first_divergence = result.samples.size();
      }
    }
    result.samples.push_back(sample);
    ++sensor;
    if (!result.error.empty()) break;
  }
  return result;
}

} // namespace pta::harness
