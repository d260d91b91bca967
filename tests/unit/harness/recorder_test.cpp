// The recorder (harness/run/recorder): what it makes of the frames of a run, in whatever order the bus delivers them.

#include "harness/run/recorder.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace pta::harness {
namespace {

/// Keeps every row the recorder hands on.
struct Rows final : TraceSink {
  void add(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

/// A bus that takes every frame and delivers none: the test hands the recorder its frames itself.
class Sink final : public protocol::Transport {
public:
  bool send(const protocol::CanFrame&) override { return true; }
  std::optional<protocol::CanFrame> receive(std::chrono::nanoseconds) override { return std::nullopt; }
  [[nodiscard]] std::string error() const override { return ""; }
  [[nodiscard]] std::uint64_t malformed_input() const override { return 0; }
  [[nodiscard]] std::string describe() const override { return "sink"; }
};

// Status A (the reference) and B (the flows and the integrator) come at 500 Hz each, and on a busy host the first B
// can land a period before the first A: the row must not claim a status whose y_d is still 0 m (it drew the position
// axis down to 0 mm in a CI run of fault_sensor_dropout).
TEST(Recorder, ARowHasAStatusOnlyOnceBothHalvesHaveArrived) {
  Scenario scenario;
  scenario.duration = 1.0;
  const model::Plant plant = test::pta200();
  Sink bus;
  const std::string log_path = (std::filesystem::temp_directory_path() / "recorder_test_frames.log").string();
  RunResult result;
  Rows trace;
  {
    protocol::LogWriter log(log_path, "vcan0");
    Recorder recorder(scenario, 1e-3, plant, bus, log, result, trace, false, [](double) {});
    protocol::Sensor sensor;
    sensor.position = 0.018;
    sensor.pressure = 18100;
    protocol::ControllerStatusA a;
    a.reference_position = 0.018;
    protocol::ControllerStatusB b;
    b.integrator_pressure = 12;
    protocol::CanFrame frame;
    const auto deliver = [&](const auto& message) {
      ASSERT_TRUE(protocol::encode(message, frame));
      recorder.on_frame(frame);
    };
    for (int k = 0; k < 3; ++k) {
      sensor.sensor_counter = k;
      deliver(sensor);
      if (k == 0) deliver(b);
      if (k == 1) deliver(a);
    }
    recorder.finish_rows();
  }
  std::filesystem::remove(log_path);
  ASSERT_EQ(trace.rows.size(), 3u);
  EXPECT_FALSE(trace.rows[0].has_status) << "status B alone: y_d would be drawn at 0 m";
  EXPECT_TRUE(trace.rows[1].has_status);
  EXPECT_TRUE(trace.rows[1].reference_fresh);
  EXPECT_DOUBLE_EQ(trace.rows[1].y_d, 0.018);
  EXPECT_DOUBLE_EQ(trace.rows[1].integrator, 12.0);
  EXPECT_TRUE(trace.rows[2].has_status) << "held from the period before";
  EXPECT_FALSE(trace.rows[2].reference_fresh);
}

} // namespace
} // namespace pta::harness
