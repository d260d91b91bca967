// The diagnosis library's parts that the integration tests (tests/integration/diagnosis.py) see only through a
// verdict: the smoothing that starts every segment, the replay against the rig's own physics, the recording rules.

#include "diagnose/diagnose.hpp"
#include "diagnose/recording.hpp"
#include "diagnose/replay.hpp"
#include "model/effects.hpp"
#include "model/file/plant_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pta::diagnose {
namespace {

const model::Plant& reference_plant() {
  static const model::Plant plant = file::load_plant(PTA_SOURCE_DIR "/scenarios/plants/pta200.yaml");
  return plant;
}

TEST(Smooth, ACubicIsReproducedWithItsRateAndAccelerationAtTheEndsToo) {
  constexpr double period = 1e-3;
  std::vector<double> signal;
  const auto cubic = [](double t) { return 0.02 + 0.3 * t - 2.0 * t * t + 5.0 * t * t * t; };
  for (int k = 0; k < 200; ++k) signal.push_back(cubic(k * period));
  const Smoothed s = smooth(signal, period, 10);
  for (int k : {0, 3, 100, 196, 199}) {
    const double t = k * period;
    EXPECT_NEAR(s.value[static_cast<size_t>(k)], cubic(t), 1e-12) << k;
    EXPECT_NEAR(s.rate[static_cast<size_t>(k)], 0.3 - 4.0 * t + 15.0 * t * t, 1e-8) << k;
    EXPECT_NEAR(s.acceleration[static_cast<size_t>(k)], -4.0 + 30.0 * t, 1e-4) << k;
  }
}

/// A recording of the rig's physics itself, without noise: the valve swept through filling and venting.
Recording simulated(const model::Effects& effects, double seconds) {
  const model::Plant& plant = reference_plant();
  const model::RigPhysics physics(plant, effects, emulator::RigSettings{}.relief);
  model::RigPhysicsState x = physics.at(plant.rest_state(*plant.rest_pressure(0.022)));
  Recording r;
  r.source = "simulated";
  constexpr double period = 1e-3;
  for (int k = 0; k * period < seconds; ++k) {
    const double t = k * period;
    r.t.push_back(t);
    r.z.push_back(x.plant.z);
    r.p_rel.push_back(x.plant.p_rel);
    r.v.push_back(0.08 * std::sin(2.0 * M_PI * 0.7 * t));
    x = physics.advance(x, r.v.back(), period, 1);
  }
  return r;
}

TEST(Replay, TheRigsOwnPhysicsReplaysItsRecordingToTheSmoothingsAccuracy) {
  const Recording r = simulated({}, 3.0);
  const ReplayData data = prepare_replay(r, check_recording(r, reference_plant()), 0.3);
  const Model nominal{&reference_plant(), {}, {}};
  const Agreement a = agreement(r, predict_all(nominal, data), [](size_t) { return true; });
  EXPECT_LT(a.rms_z, 1e-7);  // m: the smoothed start's velocity error, no more
  EXPECT_LT(a.rms_p, 0.5);   // Pa
  EXPECT_GT(a.fit_z, 99.9);
}

TEST(Replay, AHiddenLeakShowsAsAPressureMisfitThatTheLeakRemoves) {
  model::Effects leak;
  leak.leak_conductance = 2e-10;
  const Recording r = simulated(leak, 3.0);
  const ReplayData data = prepare_replay(r, check_recording(r, reference_plant()), 0.3);
  Model m{&reference_plant(), {}, {}};
  const auto all = [](size_t) { return true; };
  const double nominal = agreement(r, predict_all(m, data), all).rms_p;
  m.conditions.effects.leak_conductance = 2e-10;
  const double with_leak = agreement(r, predict_all(m, data), all).rms_p;
  EXPECT_GT(nominal, 20.0); // Pa
  EXPECT_LT(with_leak, 0.5);
}

TEST(NoiseFloor, IsTheWhiteNoiseUnderASmoothSignalWithFastMoves) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 2e-6); // m
  std::vector<double> z;
  for (int k = 0; k < 60000; ++k) {
    const double t = k * 1e-3;
    const double step = (k / 3000) % 2 == 0 ? 0.018 : 0.026; // moves of 8 mm in one sample: a few outliers
    z.push_back(step + 1e-3 * std::sin(2.0 * t) + noise(random));
  }
  EXPECT_NEAR(diagnose::noise_floor(z), 2e-6, 0.1e-6);
  std::vector<double> quiet(z.size(), 0.02);
  EXPECT_EQ(diagnose::noise_floor(quiet), 0.0);
}

TEST(CheckRecording, AGapIsRefusedNamingTheSampleAndItsTime) {
  Recording r = simulated({}, 2.5);
  r.t.erase(r.t.begin() + 1000, r.t.begin() + 1010);
  r.v.resize(r.t.size());
  r.z.resize(r.t.size());
  r.p_rel.resize(r.t.size());
  try {
    (void)check_recording(r, reference_plant());
    FAIL() << "a gap was accepted";
  } catch (const RecordingError& e) {
    EXPECT_STREQ(e.what(), "simulated: sample 1001 (t = 1.01 s): a step of 0.011 s where the recording's period is "
                           "0.001 s: samples are missing (a gap) or time is irregular");
  }
}

} // namespace
} // namespace pta::diagnose
