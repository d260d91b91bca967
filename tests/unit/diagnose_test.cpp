// The diagnosis library's parts that the integration tests (tests/integration/diagnosis/diagnosis.py) see only through
// a verdict: the smoothing that starts every segment, the replay against the rig's own physics, the recording rules.

#include "diagnose/candidates.hpp"
#include "diagnose/diagnose.hpp"
#include "diagnose/recording.hpp"
#include "diagnose/shooting.hpp"
#include "model/effects.hpp"
#include "model/file/plant_file.hpp"
#include "model/quantities.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>

namespace pta::diagnose {
namespace {

const model::Plant& reference_plant() {
  static const model::Plant plant = file::load_plant(PTA_SOURCE_DIR "/scenarios/plants/pta200.yaml");
  return plant;
}

TEST(Declarations, EveryCandidateIsAConditionAndEveryEffectACandidate) {
  std::set<std::string_view> candidate_names;
  for (const Candidate& c : candidates()) {
    const emulator::Condition* condition = emulator::condition_named(c.effect);
    ASSERT_NE(condition, nullptr) << c.effect << " is a candidate the emulator cannot run";
    EXPECT_EQ(c.unit, condition->unit()) << c.effect;
    EXPECT_TRUE(condition->allows(c.lower) && condition->allows(c.upper)) << c.effect;
    if (!c.refines.empty()) {
      EXPECT_NE(candidate_named(c.refines), nullptr) << c.effect;
    }
    candidate_names.insert(c.effect);
  }
  // Every condition that is a property of a rig is a candidate, but for the shape of a candidate's law.
  const std::set<std::string_view> shapes = {"stribeck_velocity"};
  for (const emulator::Condition& c : emulator::conditions()) {
    if (c.name.empty() || c.fault() || shapes.contains(c.name)) continue;
    EXPECT_TRUE(candidate_names.contains(c.name)) << c.name << " is no candidate";
  }
  for (const ConfoundedPair& p : confounded_pairs())
    EXPECT_TRUE(candidate_named(p.first) != nullptr && candidate_named(p.second) != nullptr) << p.first << p.second;
}

TEST(Declarations, EveryConditionSetsAFieldOfItsOwn) {
  // Two entries that wrote the same field would make one effect the other's alias.
  for (const emulator::Condition& a : emulator::conditions())
    for (const emulator::Condition& b : emulator::conditions()) {
      if (&a == &b || a.field == nullptr || b.field == nullptr) continue;
      emulator::RigConditions conditions;
      EXPECT_NE(&a.field(conditions), &b.field(conditions))
          << a.name << a.inject_name << " " << b.name << b.inject_name;
    }
}

TEST(Declarations, TheDocsTablesOfCandidatesAreTheGeneratedOnes) {
  test::expect_generated_docs("docs/diagnosis.md", "diagnose::candidates_markdown()", candidates_markdown(),
                              "diagnose_test");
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

/// A recording of the rig's physics itself, without noise: the valve swept through filling and venting; the position
/// read with `play` (m) of backlash.
Recording simulated(const model::Effects& effects, double seconds, double play = 0.0) {
  const model::Plant& plant = reference_plant();
  const model::RigPhysics physics(plant, effects, emulator::RigSettings{}.relief);
  model::RigPhysicsState x = physics.at(plant.rest_state(*plant.rest_pressure(0.022)));
  Recording r;
  r.source = "simulated";
  constexpr double period = 1e-3;
  for (int k = 0; k * period < seconds; ++k) {
    const double t = k * period;
    r.t.push_back(t);
    r.z.push_back(model::play_step(r.z.empty() ? x.plant.z : r.z.back(), x.plant.z, play));
    r.p_rel.push_back(x.plant.p_rel);
    r.v.push_back(0.08 * std::sin(2.0 * M_PI * 0.7 * t));
    x = physics.advance(x, r.v.back(), period, 1);
  }
  return r;
}

TEST(Replay, TheRigsOwnPhysicsReplaysItsRecordingToTheSmoothingsAccuracy) {
  const Recording r = simulated({}, 3.0);
  const ShootingData data = prepare_shooting(r, check_recording(r, reference_plant()), 0.3);
  const Model nominal{&reference_plant(), {}, {}};
  const Agreement a = agreement(r, predict_all(nominal, data), [](size_t) { return true; });
  EXPECT_LT(a.rms_z, 1e-7); // m: the smoothed start's velocity error, no more
  EXPECT_LT(a.rms_p, 0.5);  // Pa
  EXPECT_GT(a.fit_z, 99.9);
}

/// The replay of r over all its segments on the nominal model, and on the model with `set` applied.
std::pair<Agreement, Agreement> nominal_and_with(const Recording& r, const std::function<void(Model&)>& set) {
  const ShootingData data = prepare_shooting(r, check_recording(r, reference_plant()), 0.3);
  Model m{&reference_plant(), {}, {}};
  const auto all = [](size_t) { return true; };
  const Agreement nominal = agreement(r, predict_all(m, data), all);
  set(m);
  return {nominal, agreement(r, predict_all(m, data), all)};
}

TEST(Replay, AHiddenLeakShowsAsAPressureMisfitThatTheLeakRemoves) {
  model::Effects leak;
  leak.leak_conductance = 2e-10;
  const auto [nominal, with_leak] =
      nominal_and_with(simulated(leak, 3.0), [](Model& m) { m.conditions.effects.leak_conductance = 2e-10; });
  EXPECT_GT(nominal.rms_p, 20.0); // Pa
  EXPECT_LT(with_leak.rms_p, 0.5);
}

TEST(Replay, APositionSensorsBacklashIsReplayedAsThePlayOfItsReading) {
  const auto [nominal, with_play] =
      nominal_and_with(simulated({}, 3.0, 30e-6), [](Model& m) { m.conditions.sensor.position_backlash = 30e-6; });
  EXPECT_GT(nominal.rms_z, 5e-6); // m
  EXPECT_LT(with_play.rms_z, 1e-6);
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

/// `r` without the samples [from, from + count).
Recording without(Recording r, size_t from, size_t count) {
  for (std::vector<double>* column : {&r.t, &r.v, &r.z, &r.p_rel}) {
    const auto first = column->begin() + static_cast<std::ptrdiff_t>(from);
    column->erase(first, first + static_cast<std::ptrdiff_t>(count));
  }
  return r;
}

/// The message check_recording refuses `r` with, or "" when it takes it.
std::string refusal(const Recording& r) {
  try {
    (void)check_recording(r, reference_plant());
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "";
}

// Recorders drop frames: gaps of whole periods up to 50 are taken and listed, each segment ends before one and each
// stretch is smoothed alone; a longer gap, more than 5 % missing or a step of no whole number of periods are refused.
TEST(CheckRecording, GapsUpToFiftyPeriodsAreTakenAndNoSegmentSpansOne) {
  const Recording full = simulated({}, 2.5);
  const Recording r = without(without(full, 1800, 50), 1000, 10);
  EXPECT_EQ(refusal(r), "");
  const std::vector<Gap> gaps = gaps_of(r, 1e-3);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].before, 1000u);
  EXPECT_EQ(gaps[0].missing, 10u);
  EXPECT_NEAR(gaps[0].start, 0.999, 1e-12);
  EXPECT_NEAR(gaps[0].duration, 0.011, 1e-12);
  EXPECT_EQ(gaps[1].missing, 50u);
  const ShootingData data = prepare_shooting(r, 1e-3, 0.3);
  for (const Segment& s : data.segments)
    for (const Gap& g : gaps) EXPECT_FALSE(s.begin < g.before && g.before <= s.end) << "a segment spans a gap";
  // Smoothed alone: the stretch's value at the gap's edge is its own, not pulled towards the far side.
  EXPECT_NEAR(data.z.value[999], r.z[999], 1e-6);

  EXPECT_EQ(refusal(without(full, 1000, 51)), "simulated: sample 1001 (t = 1.051 s): a step of 0.052 s where the "
                                              "recording's period is 0.001 s: 51 samples are missing, a gap longer "
                                              "than the 50 periods a recording may drop at once");
  Recording many = full;
  for (size_t k = 0; k < 4; ++k) many = without(many, 300 + 400 * k, 40);
  EXPECT_EQ(refusal(many),
            "simulated: 160 of 2500 samples are missing in gaps, more than the 5 % a recording may drop");
  Recording odd = full;
  for (size_t k = 1200; k < odd.size(); ++k) odd.t[k] += 0.0015;
  EXPECT_EQ(refusal(odd), "simulated: sample 1201 (t = 1.2015 s): a step of 0.0025 s where the recording's period is "
                          "0.001 s: time is irregular (not a whole number of periods)");
}

// A stick-slip jump (the travel at rest, then 300 um in 40 ms, then at rest again) is cut out of the segments with
// cut_breakaways: the segments end where it leaves rest and start again once it is at rest; the holds between jumps,
// shorter than a segment, are segments of their own. Without, the segments run through it.
TEST(PrepareShooting, WithCutBreakawaysNoSegmentSpansAStickSlipJump) {
  Recording r;
  r.source = "stick-slip";
  constexpr double period = 1e-3, jump = 3e-4; // s, m
  const auto travel = [&](size_t k) {          // m: at rest but for a smooth jump at 400 ms and another at 600 ms
    const double t = static_cast<double>(k) * period;
    const auto jumped = [&](double at) { // of the jump at `at` (s), from 0 to 1
      const double s = std::clamp((t - at) / 0.04, 0.0, 1.0);
      return s * s * (3 - 2 * s);
    };
    return 0.02 + jump * (jumped(0.4) + jumped(0.6));
  };
  for (size_t k = 0; k < 1500; ++k) {
    r.t.push_back(static_cast<double>(k) * period);
    r.v.push_back(0.0);
    r.z.push_back(travel(k));
    r.p_rel.push_back(3e4);
  }
  const auto spans = [](const Segment& s, size_t k) { return s.begin < k && k <= s.end; };
  const ShootingData cut = prepare_shooting(r, period, 0.3, true);
  ASSERT_EQ(cut.breakaways.size(), 2u);
  EXPECT_TRUE(cut.breakaways[0].from > 380 && cut.breakaways[0].from <= 405) << cut.breakaways[0].from;
  for (const Segment& s : cut.segments)
    for (size_t k = 405; k < 435; ++k) EXPECT_FALSE(spans(s, k) || spans(s, k + 200)) << s.begin << "-" << s.end;
  // The hold between the jumps (from about 450 to 600 ms) is a segment of its own.
  EXPECT_TRUE(std::any_of(cut.segments.begin(), cut.segments.end(),
                          [](const Segment& s) { return s.begin > 440 && s.end < 610 && s.end - s.begin >= 100; }));
  const ShootingData whole = prepare_shooting(r, period, 0.3);
  EXPECT_EQ(whole.breakaways.size(), 2u) << "found, not cut";
  EXPECT_TRUE(
      std::any_of(whole.segments.begin(), whole.segments.end(), [&](const Segment& s) { return spans(s, 420); }));
}

TEST(CheckRecording, ARecordingWithoutExcitationIsRefusedNotDiagnosed) {
  Recording r = simulated({}, 2.5);
  std::fill(r.v.begin(), r.v.end(), 0.0);
  std::fill(r.z.begin(), r.z.end(), r.z.front());
  std::fill(r.p_rel.begin(), r.p_rel.end(), r.p_rel.front());
  try {
    (void)check_recording(r, reference_plant());
    FAIL() << "a recording in which nothing moves was accepted";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("simulated: no excitation: z, p_rel and v stay within one step of the wire"),
              std::string::npos)
        << e.what();
  }
  r.v[1200] = 2.0 / 32767.0; // one valve step: something to tell causes apart by
  EXPECT_NO_THROW((void)check_recording(r, reference_plant()));
}

// A long recording is diagnosed on blocks spread over it, first and last included, so that the fits' cost stops
// growing with it; a short one is one block of the whole, its samples unchanged.
TEST(Blocks, ALongRecordingIsDiagnosedOnBlocksSpreadOverItAndAShortOneWhole) {
  const Recording r = simulated({}, 10.0);
  const std::vector<Block> whole = blocks_of(r, 10.0, 2.0);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].begin, 0u);
  EXPECT_EQ(whole[0].end, r.size());
  EXPECT_EQ(samples_of(r, whole).z, r.z);

  const std::vector<Block> blocks = blocks_of(r, 6.0, 2.0); // 3 blocks of 2 s over 10 s: at 0, 4 and 8 s
  ASSERT_EQ(blocks.size(), 3u);
  for (size_t i = 0; i < blocks.size(); ++i) {
    EXPECT_NEAR(blocks[i].start, 4.0 * static_cast<double>(i), 1.5e-3) << i;
    EXPECT_NEAR(blocks[i].duration, 2.0, 1.5e-3) << i;
  }
  EXPECT_EQ(blocks.back().end, r.size());
  const Recording samples = samples_of(r, blocks);
  size_t in_blocks = 0;
  for (const Block& b : blocks) in_blocks += b.end - b.begin;
  EXPECT_EQ(samples.size(), in_blocks);
  EXPECT_EQ(samples.t[blocks[0].end - blocks[0].begin], r.t[blocks[1].begin]);
  // The step between two blocks is never spanned by a segment.
  const ShootingData data = prepare_shooting(samples, 1e-3, 0.3);
  const std::vector<Gap> joins = gaps_of(samples, 1e-3);
  ASSERT_EQ(joins.size(), 2u);
  for (const Segment& s : data.segments)
    for (const Gap& g : joins) EXPECT_FALSE(s.begin < g.before && g.before <= s.end) << "a segment spans two blocks";

  model::Effects leak;
  leak.leak_conductance = 2e-10;
  Options options;
  options.candidates = {"leak_conductance", "mass_error"};
  options.longest_replay = 6.0;
  options.block_duration = 2.0;
  const Diagnosis d = diagnose({&reference_plant(), {}, {}}, simulated(leak, 10.0), options, [](const std::string&) {});
  EXPECT_EQ(d.blocks.size(), 3u);
  EXPECT_EQ(d.diagnosed.size(), samples.size());
  EXPECT_EQ(d.nominal_prediction.z.size(), samples.size());
  ASSERT_EQ(d.causes.size(), 1u);
  EXPECT_EQ(d.causes[0].effect, "leak_conductance");
  EXPECT_NEAR(d.causes[0].value, 2e-10, 0.02e-10);
}

} // namespace
} // namespace pta::diagnose
