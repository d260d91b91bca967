// pta-controller: the paper's controller as a process on the rig's bus. It steps once per sensor frame, answers with
// a valve command, accepts motion commands and publishes its status. It cannot tell the emulator from the rig.

#include "controller/file/controller_file.hpp"
#include "controller/node.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/transport.hpp"

#include "common/program.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>

namespace {

using namespace pta;

std::atomic<bool> stop_requested{false};
void request_stop(int) { stop_requested = true; }

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"pta-controller: the paper's PTA controller with anti-windup, on a CAN bus"};
  pta::program::set_up(app, "pta-controller");
  std::string controller_path, transport = "socketcand://127.0.0.1:29536/vcan0";
  app.add_option("controller", controller_path, "controller file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--transport", transport, protocol::transport_help())->capture_default_str();
  protocol::TransportOptions transport_options;
  app.add_option("--busy-poll", transport_options.busy_poll,
                 "s to poll the bus before blocking for a frame (socketcand or served bus): a faster lockstep where "
                 "every busy node has a core of its own, slower where they share one")
      ->check(pta::program::within(0.0, 1.0, "s"));
  bool test_mode = false;
  app.add_flag(
      "--test-mode", test_mode,
      "obey TestControl frames (the emulator's lockstep); without it they are counted and ignored, as on a rig");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pta::usage_exit(app, e);
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  try {
    const file::ControllerFile config = file::load_controller(controller_path);
    for (const std::string& warning : config.warnings) spdlog::warn("{}", warning);
    const model::Plant model = file::load_plant(config.model_path);
    const controller::Controller controller(model, config.settings);
    const auto bus = protocol::open_transport(transport, transport_options);
    spdlog::info("{} (model {}) on {}", controller_path, config.model_path, bus->describe());
    controller::ControllerNode node(controller, *bus, test_mode);
    // Frames of its own ids from someone else and refused test frames: logged at most once a second, when they grew.
    std::uint64_t reported_foreign = 0, reported_refused = 0;
    auto reported_at = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    const auto report_intruders = [&] {
      if (node.foreign_own_id_frames() == reported_foreign && node.test_frames_refused() == reported_refused) return;
      if (std::chrono::steady_clock::now() - reported_at < std::chrono::seconds(1)) return;
      spdlog::warn("frames of the controller's own ids from another sender {} (ignored); test frames outside test "
                   "mode {} (ignored)",
                   node.foreign_own_id_frames(), node.test_frames_refused());
      reported_foreign = node.foreign_own_id_frames();
      reported_refused = node.test_frames_refused();
      reported_at = std::chrono::steady_clock::now();
    };
    const auto timeout = std::chrono::duration<double>(config.settings.limits.sensor_timeout);
    auto last_frame = std::chrono::steady_clock::now();
    while (!stop_requested) {
      const auto frame = bus->receive(std::chrono::duration_cast<std::chrono::nanoseconds>(timeout));
      if (!bus->error().empty()) throw std::runtime_error(bus->error());
      if (frame) {
        if (frame->id == protocol::Message<protocol::Sensor>::spec.id) last_frame = std::chrono::steady_clock::now();
        node.handle(*frame);
        report_intruders();
      } else if (node.should_announce()) {
        node.announce();
      } else if (!node.in_lockstep()) {
        const double silent = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame).count();
        node.silence(silent);
        last_frame = std::chrono::steady_clock::now();
      }
    }
    node.close_valve();
    spdlog::info("stopped: valve closed; steps {}, saturated {}, missed sensor frames {}, bad frames {}, frames of the "
                 "controller's own ids from another sender {}, test frames outside test mode {}",
                 node.steps(), node.saturated_steps(), node.missed_sensor_frames(), node.bad_frames(),
                 node.foreign_own_id_frames(), node.test_frames_refused());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return pta::exit_bad_input;
  }
  return 0;
}
