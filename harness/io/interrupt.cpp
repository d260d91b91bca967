#include "harness/io/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace pta::harness {
namespace {

std::atomic<int> caught{0};
void note_signal(int signal) { caught = signal; }

} // namespace

void catch_interrupts() {
  struct sigaction action = {};
  action.sa_handler = note_signal;
  action.sa_flags = SA_RESETHAND; // a second signal takes the default action
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interrupt_signal() { return caught.load(std::memory_order_relaxed); }

InterruptsCaught::InterruptsCaught() {
  caught = 0;
  sigaction(SIGINT, nullptr, &interrupt_);
  sigaction(SIGTERM, nullptr, &terminate_);
  catch_interrupts();
}

InterruptsCaught::~InterruptsCaught() {
  sigaction(SIGINT, &interrupt_, nullptr);
  sigaction(SIGTERM, &terminate_, nullptr);
  caught = 0;
}

} // namespace pta::harness
