#include "harness/io/child_process.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace pta::harness {

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path,
                           pid_t group, int death_signal)
    : name_(std::move(name)), log_(log_path) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log = log_.descriptor();
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(name_ + ": fork failed");
  if (pid_ == 0) {
    ::setpgid(0, group);
    // A harness that died between fork and prctl sends no death signal: then end at once.
    if (::prctl(PR_SET_PDEATHSIG, death_signal) != 0 || ::getppid() != parent) ::_exit(127);
    ::dup2(log, 1);
    ::dup2(log, 2);
    // Nothing of the harness's but the log: a child holding the served bus's sockets would keep a connection of
    // another child open after that one's end.
    ::close_range(3, ~0U, 0);
    ::execv(args[0], args.data());
    std::fprintf(stderr, "cannot start %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  ::setpgid(pid_, group == 0 ? pid_ : group); // also here, so that the group exists when the next child joins it
  std::string command;
  for (const auto& a : argv) command += (command.empty() ? "" : " ") + a;
  spdlog::debug("started {} (pid {}, log {}): {}", name_, pid_, log_path, command);
}

ChildProcess::~ChildProcess() { stop(); }

ServedBus serve_bus_for_children(const std::string& port_file, protocol::HostedBus::Serving serving) {
  ServedBus served;
  served.bus = std::make_unique<protocol::HostedBus>("127.0.0.1", 0, "vcan0", serving);
  protocol::write_port_file(port_file, served.bus->port());
  served.spec = "socketcand://127.0.0.1:" + std::to_string(served.bus->port()) + "/vcan0";
  return served;
}

void ServedBus::report_trouble() const {
  if (const std::string trouble = protocol::describe_trouble(bus->counters()); !trouble.empty())
    spdlog::warn("the run's bus: {}", trouble);
}

bool ChildProcess::running() {
  if (ended_ || pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
  ended_ = true;
  if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) signal_ = WTERMSIG(status);
  log_.finish(); // its output is complete once it has ended
  if (!log_.error().empty()) spdlog::warn("{}", log_.error());
  return false;
}

bool ChildProcess::wait(double timeout) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (running()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void ChildProcess::terminate() {
  if (running()) ::kill(pid_, SIGTERM);
}

void ChildProcess::stop(double grace) {
  terminate();
  if (!wait(grace)) kill_now();
}

void ChildProcess::kill_now() {
  if (!running()) return;
  ::kill(pid_, SIGKILL);
  (void)wait(10.0);
}

std::string ChildProcess::how_it_ended() const {
  if (!ended_) return "running";
  if (signal_ != 0) return "killed by signal " + std::to_string(signal_) + " (" + strsignal(signal_) + ")";
  return "exited with " + std::to_string(exit_code_);
}

} // namespace pta::harness
