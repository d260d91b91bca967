#pragma once
// The targets a scenario runs on, behind one interface: the recorder's loop (harness/run/run.cpp) takes frames from
// whichever it is. Processes: pta-emulator and the controller build on a bus the harness serves, or a rig's bus with
// the controller build; in-process: the rig node and the controller node in the harness's thread, on an in-process bus.

#include "controller/file/controller_file.hpp"
#include "emulator/command_line.hpp"
#include "harness/run/recorder.hpp"
#include "harness/run/run.hpp"

#include <memory>
#include <optional>

namespace pta::harness {

/// What every target needs before it starts: the controller's file and model, the rig the scenario asks for.
struct RunSetup {
  file::ControllerFile controller_file;
  model::Plant controller_model;
  model::Plant rig_plant;
  emulator::RigDescription rig;
};

class RunTarget {
public:
  virtual ~RunTarget() = default;
  /// The harness's end of the bus.
  [[nodiscard]] virtual protocol::Transport& bus() = 0;
  /// Whether the harness answers each sensor frame (a lockstep emulator in another process waits for it).
  [[nodiscard]] virtual bool answers_lockstep() const = 0;
  /// Up to the first frame of the run; a failure goes to result.error.
  virtual void start(RunResult& result) = 0;
  /// The next frame for the recorder at emulated time `now`; nullopt when the run is over, when it failed
  /// (result.error) and nothing more can come, or in a failed run's tail when the frames stop.
  [[nodiscard]] virtual std::optional<protocol::CanFrame> next_frame(double now, RunResult& result) = 0;
  /// The scenario's fault: the controller build dies now.
  virtual void kill_controller(double now, RunResult& result) = 0;
  /// The run is cut short at emulated time `now`: the controller stops first (it closes the valve; a lockstep
  /// emulator is told to go on without it, so that its watchdog acts), the rig goes on for the recording's tail.
  virtual void stop_controller(double now, RunResult& result) = 0;
  /// After the last period: the frames that answer it, then everything stopped and its statistics read.
  virtual void finish(Recorder& recorder, RunResult& result) = 0;
};

/// The target of the scenario: in-process for `target: inproc`, processes otherwise. Throws std::runtime_error when
/// an executable is missing.
[[nodiscard]] std::unique_ptr<RunTarget> make_target(const Scenario& s, const RunSetup& setup,
                                                     const RunOptions& options);

} // namespace pta::harness
