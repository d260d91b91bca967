// The wire: DBC reader, codec with range and counter checks, candump log lines.

#include "protocol/codec.hpp"
#include "protocol/dbc.hpp"
#include "protocol/log/candump_log.hpp"
#include "protocol/log/frame_log.hpp"
#include "protocol/socketcand.hpp"
#include "protocol/transport.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace pta::protocol {
namespace {

TEST(Dbc, GeneratedHeaderMatchesTheDbcFile) {
  const auto messages = dbc::load(test::source_path("protocol/pta.dbc"));
  ASSERT_EQ(messages.size(), std::size(all_messages));
  for (size_t k = 0; k < messages.size(); ++k) {
    const MessageSpec& spec = *all_messages[k];
    EXPECT_EQ(spec.id, messages[k].id);
    EXPECT_EQ(spec.dlc, messages[k].dlc);
    ASSERT_EQ(spec.signals.size(), messages[k].signals.size());
    for (size_t s = 0; s < spec.signals.size(); ++s) {
      EXPECT_EQ(spec.signals[s].start_bit, messages[k].signals[s].start_bit);
      EXPECT_EQ(spec.signals[s].factor, messages[k].signals[s].factor);
      ASSERT_EQ(spec.signals[s].values.size(), messages[k].signals[s].values.size());
      for (size_t v = 0; v < spec.signals[s].values.size(); ++v)
        EXPECT_EQ(spec.signals[s].values[v].name, messages[k].signals[s].values[v].second);
    }
    EXPECT_EQ(spec.cycle_time, messages[k].cycle_time_ms / 1000.0);
  }
}

TEST(Dbc, ScalingsResolveOneMicronAndOnePascal) {
  EXPECT_LE(Message<Sensor>::spec.signals[0].factor, 1e-6);
  EXPECT_LE(Message<Sensor>::spec.signals[1].factor, 1.0);
  EXPECT_LE(Message<MotionCommand>::spec.signals[0].factor, 1e-6);
  EXPECT_LE(Message<ControllerStatusA>::spec.signals[1].factor, 1.0);
}

// What CAN tools show (issue 16): a cycle time on each periodic frame, a name for each value of a flag or an
// enumeration, and a comment on every signal.
TEST(Dbc, PeriodicFramesHaveCycleTimesAndEverySignalIsDescribed) {
  EXPECT_EQ(Message<Sensor>::spec.cycle_time, 0.001);
  EXPECT_EQ(Message<ValveCommand>::spec.cycle_time, 0.001);
  EXPECT_EQ(Message<ControllerStatusA>::spec.cycle_time, 0.002);
  EXPECT_EQ(Message<HeartbeatRig>::spec.cycle_time, 0.1);
  EXPECT_EQ(Message<MotionCommand>::spec.cycle_time, 0.0);
  for (const auto& message : dbc::load(test::source_path("protocol/pta.dbc")))
    for (const auto& signal : message.signals) {
      EXPECT_FALSE(signal.comment.empty()) << message.name << "." << signal.name;
      const bool counter = signal.name.find("Counter") != std::string::npos;
      if (signal.length == 1 || (signal.length == 8 && !signal.is_signed && !counter && signal.maximum == 255)) {
        EXPECT_FALSE(signal.values.empty()) << message.name << "." << signal.name << " is enumerated but has no VAL_";
      }
    }
}

TEST(Dbc, TestFramesUseIdsARigNeverUses) {
  for (const MessageSpec* spec : all_messages) {
    const bool test_frame = std::string(spec->name).rfind("Test", 0) == 0;
    EXPECT_EQ(test_frame, spec->id >= 0x7E0 && spec->id <= 0x7EF) << spec->name;
    EXPECT_LE(spec->id, 0x7FFu) << "11-bit ids only";
  }
}

void expect_refused_dbc(const std::string& text, const std::string& why) {
  try {
    (void)dbc::parse(text, "bad.dbc");
    ADD_FAILURE() << "accepted: " << why;
  } catch (const dbc::DbcError& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.dbc:", 0), 0u) << e.what();
  }
}

TEST(Dbc, BrokenDefinitionsAreRefusedWithTheLine) {
  expect_refused_dbc("BO_ 1 A: 8 X\n SG_ S : 0|8@0+ (1,0) [0|1] \"\" Y\n", "big-endian");
  expect_refused_dbc("BO_ 1 A: 8 X\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" Y\n SG_ T : 4|8@1+ (1,0) [0|1] \"\" Y\n",
                     "overlaps");
  expect_refused_dbc("BO_ 1 A: 2 X\n SG_ S : 8|16@1+ (1,0) [0|1] \"\" Y\n", "does not fit");
  expect_refused_dbc("BO_ 1 A: 8 X\nBO_ 1 B: 8 X\n", "duplicate message id");
  expect_refused_dbc("BO_ 1 A: 8 X\n SG_ S : 0|8@1+ (x,0) [0|1] \"\" Y\n", "malformed number");
  const std::string flag = "BO_ 1 A: 8 X\n SG_ S : 0|1@1+ (1,0) [0|1] \"\" Y\n";
  expect_refused_dbc(flag + "VAL_ 1 S 0 \"off\" 2 \"on\" ;\n", "does not fit");
  expect_refused_dbc(flag + "VAL_ 1 S 0 \"off\" 1 off ;\n", "malformed line");
  expect_refused_dbc(flag + "VAL_ 1 T 0 \"off\" ;\n", "no signal T");
  expect_refused_dbc(flag + "VAL_ 1 S 0 \"off\" 0 \"on\" ;\n", "repeated");
  expect_refused_dbc(flag + "BA_ \"GenMsgCycleTime\" BO_ 1 fast;\n", "malformed line");
  expect_refused_dbc(flag + "CM_ SG_ 2 S \"why\";\n", "no message with id 2");
}

TEST(Codec, EveryMessageRoundTripsWithinHalfAStep) {
  std::mt19937 random(3);
  for (const MessageSpec* spec : all_messages) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> values;
      for (const SignalSpec& s : spec->signals) {
        const double lo = std::max(s.minimum, -1e30), hi = std::min(s.maximum, 1e30);
        values.push_back(std::uniform_real_distribution<double>(lo, hi)(random));
      }
      CanFrame frame;
      ASSERT_TRUE(pack(*spec, values.data(), frame)) << spec->name;
      EXPECT_EQ(frame.id, spec->id);
      std::vector<double> decoded(values.size());
      ASSERT_EQ(unpack(*spec, frame, decoded.data()), DecodeStatus::ok) << spec->name;
      for (size_t k = 0; k < values.size(); ++k) {
        const SignalSpec& s = spec->signals[k];
        const double tolerance = s.is_float ? 1e-6 * std::abs(values[k]) : 0.5 * s.factor * (1 + 1e-9);
        EXPECT_NEAR(decoded[k], values[k], tolerance) << spec->name << "." << s.name;
      }
    }
  }
}

TEST(Codec, TypedMessagesKeepTheirFields) {
  Sensor sensor;
  sensor.position = 0.0261234;
  sensor.pressure = -45678.0;
  sensor.sensor_counter = 254;
  sensor.valve_watchdog = 1;
  CanFrame frame;
  ASSERT_TRUE(encode(sensor, frame));
  Sensor back;
  ASSERT_EQ(decode(frame, back), DecodeStatus::ok);
  EXPECT_NEAR(back.position, 0.026123, 0.5e-6);
  EXPECT_EQ(back.pressure, -45678.0);
  EXPECT_EQ(back.sensor_counter, 254.0);
  EXPECT_EQ(back.valve_watchdog, 1.0);
  EXPECT_EQ(back.sensor_fault, 0.0);
}

// The rule, written out with std::round: an integer signal's value is encoded when it lies within its DBC range
// (half a step of slack) and its rounded quotient within the raw values its bits hold, probed at both edges of both.
TEST(Codec, AValueIsEncodedExactlyWhenItRoundsIntoItsRanges) {
  int probes = 0;
  for (const MessageSpec* spec : all_messages) {
    std::vector<double> values;
    for (const SignalSpec& s : spec->signals)
      values.push_back(std::clamp(0.0, std::max(s.minimum, -1e30), std::min(s.maximum, 1e30)));
    for (size_t k = 0; k < spec->signals.size(); ++k) {
      const SignalSpec& s = spec->signals[k];
      if (s.is_float || s.length > 52) continue;
      const double lowest = s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0;
      const double highest = s.is_signed ? std::ldexp(1.0, s.length - 1) - 1.0 : std::ldexp(1.0, s.length) - 1.0;
      const double step = std::abs(s.factor);
      for (const double edge : {lowest, highest, (s.minimum - s.offset) / s.factor, (s.maximum - s.offset) / s.factor})
        for (const double offset :
             {-0.5 - 1e-6, -0.5, -0.49999999999999994, -0.25, 0.0, 0.25, 0.49999999999999994, 0.5, 0.5 + 1e-6}) {
          std::vector<double> probe = values;
          probe[k] = (edge + offset) * s.factor + s.offset;
          const double quotient = std::round((probe[k] - s.offset) / s.factor);
          const bool expected = probe[k] >= s.minimum - 0.5 * step && probe[k] <= s.maximum + 0.5 * step &&
                                quotient >= lowest && quotient <= highest;
          CanFrame frame;
          const std::string what = std::string(spec->name) + "." + s.name + " = " + std::to_string(probe[k]);
          ASSERT_EQ(pack(*spec, probe.data(), frame), expected) << what;
          ++probes;
          if (!expected) continue;
          std::vector<double> decoded(probe.size());
          (void)unpack(*spec, frame, decoded.data());
          EXPECT_EQ(decoded[k], quotient * s.factor + s.offset) << what;
        }
    }
  }
  EXPECT_GT(probes, 500);
}

TEST(Codec, OutOfRangeOrNonFiniteValuesAreNotEncoded) {
  CanFrame frame;
  frame.id = 0x123;
  ValveCommand command;
  command.spool_position = 1.5;
  EXPECT_FALSE(encode(command, frame));
  command.spool_position = std::nan("");
  EXPECT_FALSE(encode(command, frame));
  EXPECT_EQ(frame.id, 0x123u) << "frame untouched";
  command.spool_position = -1.0;
  EXPECT_TRUE(encode(command, frame));
}

TEST(Codec, WrongIdLengthOrRangeIsReported) {
  ValveCommand command;
  CanFrame frame;
  ASSERT_TRUE(encode(command, frame));
  Sensor sensor;
  EXPECT_EQ(decode(frame, sensor), DecodeStatus::wrong_id);
  frame.dlc = 4;
  EXPECT_EQ(decode(frame, command), DecodeStatus::wrong_length);
  frame.dlc = 8;
  frame.data[0] = 0x00;
  frame.data[1] = 0x80; // raw -32768: below -1
  EXPECT_EQ(decode(frame, command), DecodeStatus::out_of_range);
  EXPECT_EQ(find_message(0x7FF), nullptr);
  EXPECT_EQ(find_message(0x100), &Message<Sensor>::spec);
}

/// decode<M> (unrolled, range checks skipped where no raw value can leave the range) against unpack over the spec.
/// Returns how many of the random frames were out of range.
template <class M>
int expect_decode_matches_unpack(std::mt19937_64& random) {
  constexpr auto& spec = Message<M>::spec;
  int out_of_range = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    CanFrame frame{spec.id, static_cast<std::uint8_t>(spec.dlc), false, {}};
    const std::uint64_t bits = random();
    for (size_t k = 0; k < 8; ++k) frame.data[k] = static_cast<std::uint8_t>(bits >> (8 * k));
    M message;
    std::array<double, 64> values{};
    const DecodeStatus status = decode(frame, message);
    EXPECT_EQ(status, unpack(spec, frame, values.data())) << spec.name;
    out_of_range += status == DecodeStatus::out_of_range;
    for (size_t k = 0; k < spec.signals.size(); ++k) {
      const double value = message.*Message<M>::fields[k];
      if (std::isnan(value) && std::isnan(values[k])) continue; // a float signal's NaN bits
      EXPECT_EQ(value, values[k]) << spec.name << "." << spec.signals[k].name;
    }
  }
  return out_of_range;
}

TEST(Codec, UnrolledDecodeAgreesWithTheGenericUnpackOnRandomFrames) {
  std::mt19937_64 random(3);
  // Random bits put the position out of range mostly: the comparison is exercised, not only skipped.
  EXPECT_GT(expect_decode_matches_unpack<Sensor>(random), 1000);
  expect_decode_matches_unpack<ValveCommand>(random);
  expect_decode_matches_unpack<MotionCommand>(random);
  expect_decode_matches_unpack<MoveFeedback>(random);
  expect_decode_matches_unpack<ControllerStatusA>(random);
  expect_decode_matches_unpack<ControllerStatusB>(random);
  expect_decode_matches_unpack<EmulatorStatus>(random);
  expect_decode_matches_unpack<TestControl>(random);
  expect_decode_matches_unpack<TestInject>(random);
  expect_decode_matches_unpack<EmergencyStop>(random);
  // A counter of 8 bits over [0, 255] cannot leave its range; a 24-bit position over [-0.01, 0.2] m can.
  EXPECT_FALSE(detail::raw_can_leave_range(Message<Sensor>::spec.signals[2]));
  EXPECT_TRUE(detail::raw_can_leave_range(Message<Sensor>::spec.signals[0]));
}

TEST(Codec, RoundHalfAwayIsStdRoundForEveryMagnitude) {
  std::mt19937_64 random(3);
  std::vector<double> values = {0.0,           0.5,    0.49999999999999994, 1.5,   2.5,     0x1p51 - 0.5,
                                0x1p51 - 0.75, 0x1p51, 0x1p52 + 1,          1e300, INFINITY};
  for (int k = 0; k < 200000; ++k) {
    const int exponent = static_cast<int>(random() % 56) - 4; // from 1/16 to beyond 2^51
    const double magnitude = std::ldexp(std::uniform_real_distribution<double>(1.0, 2.0)(random), exponent);
    const double tie = std::floor(magnitude) + 0.5; // and the doubles on either side of a tie
    for (const double v : {magnitude, tie, std::nextafter(tie, 0.0), std::nextafter(tie, INFINITY)})
      values.push_back(v);
  }
  for (const double v : values)
    for (const double x : {v, -v}) ASSERT_EQ(round_half_away(x), std::round(x)) << std::hexfloat << x;
  EXPECT_TRUE(std::isnan(round_half_away(NAN)));
}

TEST(Codec, CounterCheckTellsSequenceRepeatAndJump) {
  CounterCheck check;
  EXPECT_EQ(check.check(254), CounterStatus::first);
  EXPECT_EQ(check.check(255), CounterStatus::in_sequence);
  EXPECT_EQ(check.check(0), CounterStatus::in_sequence);
  EXPECT_EQ(check.check(0), CounterStatus::repeated);
  EXPECT_EQ(check.check(4), CounterStatus::jumped);
  EXPECT_EQ(check.missed, 3);
}

TEST(CandumpLog, LinesRoundTripInTheCandumpFormat) {
  CanFrame frame{0x123, 4, false, {0xDE, 0xAD, 0xBE, 0xEF}};
  const std::string line = format_log_line(1436509053.249713, "vcan0", frame);
  EXPECT_EQ(line, "(1436509053.249713) vcan0 123#DEADBEEF");
  const auto entry = parse_log_line(line);
  ASSERT_TRUE(entry);
  EXPECT_EQ(entry->frame, frame);
  EXPECT_EQ(entry->interface, "vcan0");
  EXPECT_EQ(entry->time_us, 1436509053249713);
  const CanFrame extended{0x1234567, 0, true, {}};
  EXPECT_EQ(format_log_line(0.0015, "can0", extended), "(0.001500) can0 01234567#");
  EXPECT_EQ(parse_log_line("(0.001500) can0 01234567#")->frame, extended);
  EXPECT_EQ(parse_log_line("(0.002000) vcan0 123#R")->kind, FrameKind::remote);
}

// What a rig's candump log holds beside data frames: error frames (CAN_ERR_FLAG in the id) and CAN FD frames
// ('##') are read as such, not refused; stamps are whole microseconds, so that steps between epoch stamps are exact.
TEST(CandumpLog, StampsAreWholeMicrosecondsAndOtherFramesHaveTheirKind) {
  EXPECT_EQ(parse_log_line("(1797489765.000999) can0 20000080#0000000000000000")->kind, FrameKind::error);
  EXPECT_EQ(parse_log_line("(1797489765.001000) can0 100##1DEADBEEF")->kind, FrameKind::fd);
  const auto a = parse_log_line("(1797489765.001000) can0 100#01"),
             b = parse_log_line("(1797489765.002000) can0 100#02");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->kind, FrameKind::data);
  EXPECT_EQ(b->time_us - a->time_us, 1000);
  std::string error;
  EXPECT_FALSE(parse_log_line("(0.001000) can0 40000080#00", &error));
  EXPECT_EQ(error, "id out of range");
}

/// Every frame of `text` read as a frame log (nullopt-terminated), or the error's text.
std::pair<std::vector<LogEntry>, std::string> read_frame_log(const std::string& text) {
  std::istringstream in(text);
  std::vector<LogEntry> entries;
  try {
    FrameLogReader reader(in, "log");
    while (auto entry = reader.next()) entries.push_back(*entry);
  } catch (const std::runtime_error& e) {
    return {entries, e.what()};
  }
  return {entries, ""};
}

// Vector ASC as CANalyzer and python-can write it: the header, events that are not frames, Rx and Tx, an extended
// id; relative stamps add up; decimal bases read ids and bytes in decimal.
TEST(FrameLog, VectorAscIsReadByItsContent) {
  const auto [frames, error] = read_frame_log(
      "date Fri Dec 18 10:00:00.000 am 2026\nbase hex  timestamps absolute\ninternal events logged\n"
      "// version 9.0.0\nBegin Triggerblock Fri Dec 18 10:00:00.000 am 2026\n   0.000000 Start of measurement\n"
      "   0.001000 1  100             Rx   d 2 50 46  Length = 0 BitCount = 0 ID = 256\n"
      "   0.001200 1  110             Tx   d 1 7F\n   0.001300 1  ErrorFrame\n"
      "   0.002000 1  1234567x        Rx   r\n   0.002100 CANFD   2 Rx        100  1 0 8 8 01 02 03 04 05 06 07 08\n"
      "End TriggerBlock\n");
  ASSERT_EQ(error, "");
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[0].frame, (CanFrame{0x100, 2, false, {0x50, 0x46}}));
  EXPECT_EQ(frames[0].time_us, 1000);
  EXPECT_EQ(frames[1].frame, (CanFrame{0x110, 1, false, {0x7F}}));
  EXPECT_EQ(frames[2].kind, FrameKind::error);
  EXPECT_EQ(frames[2].interface, "can1");
  EXPECT_TRUE(frames[3].kind == FrameKind::remote && frames[3].frame.extended && frames[3].frame.id == 0x1234567);
  EXPECT_EQ(frames[4].kind, FrameKind::fd);
  EXPECT_EQ(frames[4].interface, "can2");
  const auto [relative, relative_error] =
      read_frame_log("base dec timestamps relative\n0.5 1 256 Rx d 1 80\n0.25 1 256 Rx d 1 81\n");
  ASSERT_EQ(relative_error, "");
  ASSERT_EQ(relative.size(), 2u);
  EXPECT_EQ(relative[1].time_us, 750000);
  EXPECT_EQ(relative[1].frame, (CanFrame{256, 1, false, {81}}));
}

// PEAK TRC 1.1 (offsets in ms, Rx/Tx) and 2.1 (its $COLUMNS, DT data, RR remote, errors skipped).
TEST(FrameLog, PeakTrcVersionsOneAndTwoAreRead) {
  const auto [one, one_error] = read_frame_log(
      ";$FILEVERSION=1.1\n;$STARTTIME=46000.5\n;   Message Number\n     1)         1.5  Rx         0100  2  50 46\n"
      "     2)         2.0  Error      0000  0\n     3)         3.0  Tx     00012345  1  01\n");
  ASSERT_EQ(one_error, "");
  ASSERT_EQ(one.size(), 3u);
  EXPECT_EQ(one[0].time_us, 1500);
  EXPECT_EQ(one[0].frame, (CanFrame{0x100, 2, false, {0x50, 0x46}}));
  EXPECT_EQ(one[1].kind, FrameKind::error);
  EXPECT_TRUE(one[2].frame.extended);
  const auto [two, two_error] = read_frame_log(
      ";$FILEVERSION=2.1\n;$COLUMNS=N,O,T,B,I,d,R,L,D\n      1         1.100 DT 1      0100 Rx -  2    50 46\n"
      "      2         1.200 ER 1      0000 Rx -  0\n      3         1.300 RR 1      0110 Tx -  1\n"
      "      4         1.400 FD 1      0100 Rx -  8    01 02 03 04 05 06 07 08\n");
  ASSERT_EQ(two_error, "");
  ASSERT_EQ(two.size(), 4u);
  EXPECT_EQ(two[0].time_us, 1100);
  EXPECT_EQ(two[0].frame, (CanFrame{0x100, 2, false, {0x50, 0x46}}));
  EXPECT_EQ(two[1].kind, FrameKind::error);
  EXPECT_EQ(two[2].kind, FrameKind::remote);
  EXPECT_EQ(two[3].kind, FrameKind::fd);
}

// What is none of them is refused by name and line: BLF, a text of another kind, a frame line that is not one.
TEST(FrameLog, OtherFormatsAndBadLinesAreRefusedNamingWhy) {
  EXPECT_NE(read_frame_log(std::string("LOGG\0\0\0", 7)).second.find("Vector BLF"), std::string::npos);
  EXPECT_NE(read_frame_log("t_s,v\n").second.find("log:1: not a frame log this program reads"), std::string::npos);
  EXPECT_NE(
      read_frame_log("base hex timestamps absolute\n0.1 1 100 Rx d 9 00\n").second.find("log:2: an ASC frame's DLC"),
      std::string::npos);
  EXPECT_NE(read_frame_log(";$FILEVERSION=3.0\n").second.find("version '3.0'"), std::string::npos);
  EXPECT_NE(read_frame_log("(0.001000) vcan0 100#5046 X\n").second.find("log:1: not a candump log line"),
            std::string::npos);
}

// asc2log's and python-can's lines end in the direction: the same frame as without it.
TEST(CandumpLog, ATrailingDirectionIsRead) {
  const CanFrame frame{0x100, 2, false, {0x50, 0x46}};
  for (const char* line : {"(0.001000) vcan0 100#5046 R", "(0.001000) vcan0 100#5046 T"}) {
    const auto entry = parse_log_line(line);
    ASSERT_TRUE(entry) << line;
    EXPECT_EQ(entry->frame, frame) << line;
  }
  std::string why;
  EXPECT_FALSE(parse_log_line("(0.001000) vcan0 100#5046 X", &why));
  EXPECT_NE(why.find("R or T"), std::string::npos) << why;
  EXPECT_FALSE(parse_log_line("(0.001000) vcan0 100#5046 R extra", &why));
}

TEST(CandumpLog, WriterLinesAreTheFormattedLines) {
  for (const char* interface : {"vcan0", "can-with-a-rather-long-interface-name-0"}) {
    const std::string path = ::testing::TempDir() + "/writer-lines.log";
    std::vector<std::string> expected;
    {
      LogWriter writer(path, interface);
      std::mt19937_64 random(5);
      for (int k = 0; k < 5000; ++k) {
        CanFrame frame;
        frame.extended = k % 7 == 0;
        frame.id = static_cast<std::uint32_t>(random() % (frame.extended ? 0x20000000 : 0x800));
        frame.dlc = static_cast<std::uint8_t>(random() % 9);
        for (auto& byte : frame.data) byte = static_cast<std::uint8_t>(random());
        const double time = 1e-3 * (k / 3) + (k % 11 == 0 ? 1e5 : 0.0); // shared and changing times
        writer.write(time, frame);
        expected.push_back(format_log_line(time, interface, frame));
      }
      writer.close();
    }
    std::ifstream in(path);
    std::string line;
    size_t n = 0;
    while (std::getline(in, line)) {
      ASSERT_LT(n, expected.size()) << interface;
      ASSERT_EQ(line, expected[n]) << interface << ", line " << n + 1;
      ++n;
    }
    EXPECT_EQ(n, expected.size()) << interface;
  }
}

TEST(CandumpLog, MalformedLinesAreRefusedWithAReason) {
  for (const char* bad :
       {"", "garbage", "(1.5) vcan0 123#00", "(1.000000) vcan0 12#00", "(1.000000) vcan0 123#0",
        "(1.000000) vcan0 123#GG", "(1.000000) vcan0 800#", "(1.000000) vcan0 123#001122334455667788",
        "(1.000000)vcan0 123#00", "(x.000000) vcan0 123#00", "(9223372036854775807.000000) vcan0 123#00"}) {
    std::string why;
    EXPECT_FALSE(parse_log_line(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

TEST(Timestamps, OutsideTheFormatsRangeAreRefusedByReadersAndBoundedByTheWriter) {
  // A socketcand frame with a time of 1.1e21 s once reached the writer's conversion to a 64-bit integer (the fuzzer).
  EXPECT_FALSE(socketcand::parse_frame("frame 100 1100000000000000000000.5 00"));
  EXPECT_TRUE(socketcand::parse_frame("frame 100 1436509053.249713 00"));
  EXPECT_EQ(format_timestamp(1e21), "10000000000.000000");
  EXPECT_EQ(format_timestamp(-5.0), "0.000000");
  EXPECT_EQ(format_timestamp(std::nan("")), "0.000000");
}

TEST(Transport, ASpecOfNoKindIsRefusedNamingEveryKind) {
  try {
    (void)open_transport("can0");
    FAIL() << "opened";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "transport 'can0': expected socketcan:IFACE, socketcand://HOST:PORT/CHANNEL or inproc:NAME");
  }
  EXPECT_EQ(transport_syntax(true), "socketcan:IFACE or socketcand://HOST:PORT/CHANNEL");
}

TEST(Transport, AKindRefusesABadAddressNamingTheSpec) {
  for (const auto& [spec, message] :
       {std::pair{"socketcan:", "transport 'socketcan:': needs an interface: socketcan:IFACE"},
        std::pair{"socketcand://localhost", "transport 'socketcand://localhost': needs a channel: "
                                            "socketcand://HOST:PORT/CHANNEL"}}) {
    try {
      (void)open_transport(spec);
      ADD_FAILURE() << spec << " opened";
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), message);
    }
  }
}

TEST(Transport, EachKindIsFoundByItsSchemeAndOpensThere) {
  for (const TransportKind& kind : transport_kinds()) {
    const std::string spec = std::string(kind.scheme) + std::string(kind.address);
    EXPECT_EQ(find_transport_kind(spec), &kind) << spec;
    EXPECT_NE(transport_syntax().find(spec), std::string::npos) << spec;
    EXPECT_NE(transport_help().find(spec + ": " + std::string(kind.description)), std::string::npos) << spec;
  }
  const auto a = open_transport("inproc:transport-test"), b = open_transport("inproc:transport-test");
  Sensor sensor;
  sensor.position = 0.02;
  CanFrame frame;
  ASSERT_TRUE(encode(sensor, frame));
  ASSERT_TRUE(a->send(frame));
  EXPECT_EQ(b->receive(std::chrono::nanoseconds(0)), frame);
  EXPECT_EQ(b->describe(), "inproc:transport-test");
}

} // namespace
} // namespace pta::protocol
