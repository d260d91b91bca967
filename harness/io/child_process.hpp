#pragma once
// A child process of a run: in the run's process group, its output to a log file, stopped at the end so that no
// child outlives the run, and sent its parent-death signal when the harness dies first (even by SIGKILL); how it
// ended, in words.

#include "common/file_output.hpp"
#include "protocol/bus/bus_server.hpp"

#include <csignal>
#include <memory>
#include <string>
#include <sys/types.h>
#include <vector>

namespace pta::harness {

class ChildProcess {
public:
  /// Starts argv[0] with the arguments; stdout and stderr go to `log_path` (LOG.partial until it has ended). It joins
  /// process group `group`, or leads a new one with 0. `death_signal` reaches it when the harness ends before it.
  /// Throws std::runtime_error on failure.
  ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path, pid_t group = 0,
               int death_signal = SIGKILL);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// True while it runs; reaps it once it has ended.
  bool running();
  /// SIGTERM, then SIGKILL after `grace` s; waits for it.
  void stop(double grace = 3.0);
  /// SIGTERM, without waiting.
  void terminate();
  /// SIGKILL and wait.
  void kill_now();
  /// Waits up to `timeout` s for it to end by itself; true when it did.
  bool wait(double timeout);
  /// "exited with 0", "killed by signal 9 (Killed)", "running".
  [[nodiscard]] std::string how_it_ended() const;
  [[nodiscard]] bool ended_cleanly() const { return ended_ && exit_code_ == 0 && signal_ == 0; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] pid_t pid() const { return pid_; }

private:
  std::string name_;
  common::FileOutput log_;
  pid_t pid_ = -1;
  bool ended_ = false;
  int exit_code_ = 0;
  int signal_ = 0;
};

/// The bus a run's (or a replay's) child processes share, served from the harness's own process: the harness is one
/// of its nodes without a socket hop of its own, which took paper_fig7 on processes from 1.9 to 1.1 s.
struct ServedBus {
  std::unique_ptr<protocol::HostedBus> bus;
  std::string spec; ///< the transport the children are given (socketcand://127.0.0.1:PORT/vcan0)
  /// Warns of what the bus counted going wrong (clients dropped, throttled, malformed input), if anything.
  void report_trouble() const;
};

/// A bus on 127.0.0.1, any free port, its port written to `port_file` for other clients (python-can, candump) to join.
/// Throws std::runtime_error when it cannot listen or the file cannot be written.
[[nodiscard]] ServedBus serve_bus_for_children(const std::string& port_file, protocol::HostedBus::Serving serving);

} // namespace pta::harness
