#pragma once
// The recorder: what the harness does with the frames of a run, whoever carries them (processes on a bus, or the
// in-process target).

#include "harness/run/run.hpp"
#include "model/plant.hpp"
#include "protocol/codec.hpp"
#include "protocol/log/candump_log.hpp"
#include "protocol/transport.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>

namespace pta::harness {

/// A TestControl frame of the harness (lockstep start and answers).
[[nodiscard]] protocol::CanFrame test_control(protocol::TestCommand command, int argument);

/// What the harness does with the frames of a run, whoever carries them (processes on a bus, or the in-process
/// target): records every frame and the decoded signals, sends the moves and injections at their times, and answers
/// each sensor period in lockstep.
class Recorder {
public:
  /// `on_period(now)` runs at each new sensor period after the moves and injections and before the lockstep answer;
  /// `rows` takes each period's row once the next period starts (or finish_rows() is called).
  Recorder(const Scenario& s, double period, const model::Plant& controller_model, protocol::Transport& bus,
           protocol::LogWriter& log, RunResult& result, TraceSink& rows, bool lockstep,
           std::function<void(double)> on_period)
      : s_(s), period_(period), model_(controller_model), bus_(bus), log_(log), result_(result), rows_(rows),
        lockstep_(lockstep), on_period_(std::move(on_period)),
        steps_(static_cast<std::uint64_t>(std::llround(s.duration / period))) {}

  [[nodiscard]] double now() const { return static_cast<double>(sensors_) * period_; }
  [[nodiscard]] bool finished() const { return sensors_ >= steps_; }
  /// Rows recorded so far, the current one included.
  [[nodiscard]] std::uint64_t rows() const { return rows_recorded_; }
  /// The current period's row, still taking its status and valve command; nullptr before the first sensor frame.
  [[nodiscard]] const TraceRow* current_row() const { return rows_recorded_ > 0 ? &current_ : nullptr; }
  /// The run has ended: the current row is complete and goes to the sink.
  void finish_rows();

  /// The run is cut short: no more moves, injections or scenario events (on_period), only recording and answers.
  void stop_commands() { commanding_ = false; }

  /// The controller has stopped: a lockstep emulator is told to step on without it, so that its valve watchdog acts
  /// in emulated time as a real-time rig's does.
  void controller_gone() {
    if (lockstep_) send(test_control(protocol::TestCommand::controller_gone, 0));
  }

  /// Records a frame from the bus; a new sensor period also sends the moves and injections due and the lockstep
  /// answer.
  void on_frame(const protocol::CanFrame& frame);

private:
  /// The moves and injections due at sensor time `t`, then the scenario's events of the period.
  void send_due(double t);
  /// The controller's status and valve command into the row of the period they answer.
  void decode_status(const protocol::CanFrame& frame, TraceRow& current);
  /// The bus does not echo a node's own frames: what the harness sends is recorded here.
  void send(const protocol::CanFrame& frame);

  const Scenario& s_;
  double period_; ///< s between sensor frames
  const model::Plant& model_;
  protocol::Transport& bus_;
  protocol::LogWriter& log_;
  RunResult& result_;
  TraceSink& rows_;
  TraceRow current_;
  std::uint64_t rows_recorded_ = 0;
  bool rows_finished_ = false;
  bool lockstep_;
  bool commanding_ = true;
  std::function<void(double)> on_period_;
  std::uint64_t steps_;
  std::uint64_t sensors_ = 0;
  size_t next_move_ = 0, next_injection_ = 0;
  bool status_a_seen_ = false, status_b_seen_ = false; ///< a row has a status once both halves have arrived
  protocol::CounterCheck sensor_counter_;
  std::optional<std::chrono::steady_clock::time_point> last_sensor_; ///< real time: when the last one arrived
};

} // namespace pta::harness
