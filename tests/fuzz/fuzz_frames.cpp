// Frames from the bus as the rig's nodes and the controller take them: every id (the DBC's and others), any length
// and payload, in any order, with the rig stepping between them (test mode: TestControl and TestInject are taken).
// Whatever arrives, nothing crashes and the rig's physics stay finite.
// Input: records of 11 bytes (id low, id high, dlc, 8 data bytes); a record with dlc's high bit set also steps.

#include "controller/controller.hpp"
#include "controller/file/controller_file.hpp"
#include "controller/node.hpp"
#include "emulator/rig.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/transport.hpp"

#include <cmath>
#include <cstdlib>
#include <memory>

using namespace pta;

namespace {

struct Nodes {
  model::Plant plant = file::load_plant(PTA_SOURCE_DIR "/scenarios/plants/pta200.yaml");
  file::ControllerFile controller_file = file::load_controller(PTA_SOURCE_DIR "/scenarios/controllers/paper.yaml");
  controller::Controller controller{plant, controller_file.settings};
  std::unique_ptr<protocol::Transport> controller_bus = protocol::open_transport("inproc:fuzz");
  std::unique_ptr<protocol::Transport> listener = protocol::open_transport("inproc:fuzz");
};

bool finite(const model::PlantState& x) {
  return std::isfinite(x.z) && std::isfinite(x.z_dot) && std::isfinite(x.p_rel);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Nodes nodes; // the files are read once; each input gets a fresh rig and controller state
  emulator::RigSettings settings;
  settings.test_mode = true;
  const emulator::Rig rig(nodes.plant, settings);
  emulator::RigState state = rig.start(*nodes.plant.rest_pressure(0.018));
  controller::ControllerNode node(nodes.controller, *nodes.controller_bus, true);
  for (std::size_t at = 0; at + 11 <= size; at += 11) {
    protocol::CanFrame frame;
    frame.id = (data[at] | data[at + 1] << 8) & 0x7FF;
    frame.dlc = data[at + 2] & 0x0F;
    for (std::size_t k = 0; k < 8; ++k) frame.data[k] = data[at + 3 + k];
    (void)rig.receive(state, frame);
    node.handle(frame);
    if ((data[at + 2] & 0x80) != 0) {
      const emulator::SensorOutput out = rig.step(state);
      if (!finite(state.physics.plant)) std::abort(); // the rig must refuse what would break its physics
      for (int k = 0; k < out.count; ++k) node.handle(out.frames[static_cast<std::size_t>(k)]);
    }
    while (nodes.listener->receive(std::chrono::nanoseconds(0))) {}
  }
  return 0;
}
