#pragma once
// pta-emulator's command line: the one parser of its options (emulator/main.cpp) and the one writer of the arguments
// that ask it for a given rig (the harness's processes target). Numbers are written in their shortest exact form and
// read back with from_chars, so that a rig crosses the process boundary bit for bit.

#include "common/text_digits.hpp"
#include "emulator/rig.hpp"
#include "protocol/transport.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace pta::emulator {

/// The rig a run asks for: everything about it that is fixed before it starts. A scenario builds one
/// (harness::describe_rig); the in-process target runs it as it is, pta-emulator gets it as rig_arguments().
struct RigDescription {
  std::string plant_path;
  RigSettings settings;
  double initial_pressure = 1.8e4; ///< Pa relative: the plant starts at rest there
  bool operator==(const RigDescription&) const = default;
};

/// Everything pta-emulator is asked to do.
struct EmulatorCommandLine {
  RigDescription rig;
  std::string transport = "socketcand://127.0.0.1:29536/vcan0";
  std::string serve_bus, port_file, stats_path;
  double duration = 0.0;      ///< s emulated; 0: until SIGINT/SIGTERM
  double silence_limit = 5.0; ///< s a lockstep participant may stay silent
  bool lockstep = false, lockstep_harness = false;
  protocol::TransportOptions transport_options;
};

/// Declares pta-emulator's options on `app`; after app.parse(), command_line() checks and returns what was asked.
class EmulatorOptions {
public:
  explicit EmulatorOptions(CLI::App& app);
  EmulatorOptions(const EmulatorOptions&) = delete; // the options write into this object
  EmulatorOptions& operator=(const EmulatorOptions&) = delete;
  /// Throws std::invalid_argument naming the option for a bad --effect or one outside test mode.
  [[nodiscard]] EmulatorCommandLine command_line() const;

private:
  EmulatorCommandLine line_;
  std::vector<std::string> effects_;
};

/// The arguments, after the program's name, that make pta-emulator run `rig`: the settings and every condition that
/// differs from the default, then the caller's `more` (transport, duration, lockstep, stats), then `--` and the plant
/// file, so that no path is ever read as an option (a plant file named "--help"). Throws std::invalid_argument for
/// a part of the rig no option carries (a fault that only an injection starts).
[[nodiscard]] std::vector<std::string> rig_arguments(const RigDescription& rig,
                                                     const std::vector<std::string>& more = {});

using common::exact_text; // the arguments' numbers: shortest exact text

} // namespace pta::emulator
