#include "harness/diagnosis/recording_reader.hpp"

#include "harness/io/csv.hpp"
#include "model/file/input_file.hpp"
#include "protocol/log/frame_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <regex>
#include <set>

namespace pta::harness {
namespace {

using diagnose::RecordingError;

/// Periods between two Sensor frames' stamps beyond which frames are missing: half the counter's wrap, and far more
/// than a loaded host delays a frame (tens of ms).
constexpr double stamp_gap_periods = 128.0;

diagnose::Recording read_csv_recording(const std::string& path) {
  const std::pair<const char*, const char*> quantities[] = {{"t", "s"}, {"v", ""}, {"z", "m"}, {"p_rel", "Pa"}};
  CsvTable table = read_csv(path, [&](const std::string& header) {
    return std::any_of(std::begin(quantities), std::end(quantities), [&](const auto& q) {
      const std::vector<std::string> names = quantity_headers(q.first, q.second);
      return std::find(names.begin(), names.end(), header) != names.end();
    });
  });
  // Moved out of the table: an hour at 1 kHz is 29 MB a column.
  const auto column = [&](size_t i, const char* what) {
    const auto& [name, unit] = quantities[i];
    const std::optional<size_t> k = table.find_quantity(name, unit);
    if (!k)
      throw RecordingError(path + ": no column " + quantity_names(name, unit) + " (" + what +
                           "; a recording needs t_s, v, z_m and p_rel_Pa)");
    return std::move(table.columns[*k]);
  };
  diagnose::Recording r;
  r.source = path;
  r.t = column(0, "time in s");
  r.v = column(1, "valve command in [-1, 1]");
  r.z = column(2, "travel in m");
  r.p_rel = column(3, "pressure above ambient in Pa");
  return r;
}

/// The sensor samples of a frame log (candump, ASC, TRC) in order, each with the valve command that answered it
/// (SensorCounterEcho), or the one before when none did (the valve holds it). Time is the periods the Sensor counter
/// counts (frames a logger dropped keep their places: a gap) times the median period of the log's time stamps, since a
/// real-time log's stamps carry the host's jitter, and counts from the first Sensor frame: a log's stamps are epoch
/// times (candump -l, frames.log). Error, remote and CAN FD frames and those of
/// other interfaces are counted in `content` and skipped.
diagnose::Recording read_frame_log_recording(const std::string& path, std::istream& in, const std::string& interface,
                                             FrameLogContent& content) {
  diagnose::Recording r;
  r.source = path;
  std::vector<std::int64_t> stamps; // us
  std::vector<int> counters;
  std::vector<size_t> indices; // of each Sensor frame: its period since the first, counted by the counter
  std::vector<size_t> lines;   // of each Sensor frame, for messages
  double valve = 0.0;
  std::optional<protocol::FrameLogReader> log;
  try {
    log.emplace(in, path);
  } catch (const std::runtime_error& e) {
    throw RecordingError(e.what());
  }
  content.format = protocol::to_string(log->format());
  content.interface = interface;
  const auto is_rig_frame = [](const protocol::CanFrame& frame) {
    return frame.id == protocol::Message<protocol::Sensor>::spec.id ||
           frame.id == protocol::Message<protocol::ValveCommand>::spec.id;
  };
  while (true) {
    std::optional<protocol::LogEntry> entry;
    try {
      entry = log->next();
    } catch (const std::runtime_error& e) {
      throw RecordingError(e.what());
    }
    if (!entry) break;
    const size_t number = log->line();
    const protocol::CanFrame& frame = entry->frame;
    if (!interface.empty() && entry->interface != interface) {
      ++content.other_interface_frames;
      continue;
    }
    if (entry->kind != protocol::FrameKind::data) {
      ++(entry->kind == protocol::FrameKind::error    ? content.error_frames
         : entry->kind == protocol::FrameKind::remote ? content.remote_frames
                                                      : content.fd_frames);
      continue;
    }
    if (!is_rig_frame(frame)) continue;
    if (content.interface.empty()) content.interface = entry->interface; // the first to carry the rig's frames
    if (entry->interface != content.interface)
      throw RecordingError(fmt::format("{}:{}: the rig's frames (Sensor 0x{:X}, ValveCommand 0x{:X}) are on "
                                       "interfaces '{}' and '{}': choose one with --interface NAME",
                                       path, number, protocol::Message<protocol::Sensor>::spec.id,
                                       protocol::Message<protocol::ValveCommand>::spec.id, content.interface,
                                       entry->interface));
    if (frame.id == protocol::Message<protocol::Sensor>::spec.id) {
      protocol::Sensor sensor;
      if (protocol::decode(frame, sensor) != protocol::DecodeStatus::ok)
        throw RecordingError(path + ":" + std::to_string(number) + ": a Sensor frame that does not decode");
      const int counter = static_cast<int>(sensor.sensor_counter);
      if (!counters.empty() && counter == counters.back()) continue; // a duplicate
      // Frames the logger dropped: the counter skips them, and the samples keep their places (a gap).
      indices.push_back(
          counters.empty() ? 0 : indices.back() + static_cast<size_t>((counter - counters.back() + 256) % 256));
      counters.push_back(counter);
      stamps.push_back(entry->time_us);
      lines.push_back(number);
      r.z.push_back(sensor.position);
      r.p_rel.push_back(sensor.pressure);
      r.v.push_back(valve);
    } else {
      protocol::ValveCommand command;
      if (protocol::decode(frame, command) != protocol::DecodeStatus::ok)
        throw RecordingError(path + ":" + std::to_string(number) + ": a ValveCommand frame that does not decode");
      valve = command.spool_position;
      if (!counters.empty() && static_cast<int>(command.sensor_counter_echo) == counters.back()) r.v.back() = valve;
    }
  }
  if (!interface.empty() && stamps.empty())
    throw RecordingError(path + ": no Sensor frame on interface '" + interface + "' (--interface)");
  if (stamps.size() < 3) throw RecordingError(path + ": fewer than 3 Sensor frames");
  // In whole us from the first stamp: integers a double holds exactly, so that the median step is the log's own.
  std::vector<double> micros(stamps.size());
  for (size_t k = 0; k < stamps.size(); ++k) micros[k] = static_cast<double>(stamps[k] - stamps.front());
  const double period = diagnose::median_step(micros) * 1e-6;
  if (!(period > 0.0)) throw RecordingError(path + ": the Sensor frames' time stamps do not increase");
  // The 8-bit counter hides 256 frames more: the stamps show them, beyond what a host's jitter delays a frame.
  for (size_t k = 1; k < stamps.size(); ++k) {
    const double step = (micros[k] - micros[k - 1]) * 1e-6;
    const auto counted = static_cast<double>(indices[k] - indices[k - 1]);
    if (step > (counted + stamp_gap_periods) * period)
      throw RecordingError(fmt::format("{}:{}: the Sensor frames' time stamps step by {:.4g} s where the period is "
                                       "{:.4g} s: about {} frames are missing (a gap the counter, which wraps at "
                                       "256, does not show)",
                                       path, lines[k], step, period, std::lround(step / period) - 1));
  }
  for (size_t k = 0; k < stamps.size(); ++k) r.t.push_back(static_cast<double>(indices[k]) * period);
  return r;
}

/// A line that opens a YAML document or holds a top-level key: a recording's CSV header has commas and no colon.
bool looks_like_yaml(const std::string& line) {
  static const std::regex key(R"(^(---|[A-Za-z_][A-Za-z0-9_]*:(\s.*)?)\r?$)");
  return std::regex_match(line, key);
}

/// Refuses a project YAML file given as a recording, saying which kind it is (by the top-level keys only its kind
/// has) and what to pass instead.
[[noreturn]] void refuse_yaml(const std::string& path, std::istream& in) {
  static const std::regex key(R"(^([A-Za-z_][A-Za-z0-9_]*):)");
  std::set<std::string> keys;
  std::smatch match;
  for (std::string line; std::getline(in, line);)
    if (std::regex_search(line, match, key)) keys.insert(match[1]);
  const auto has = [&](const char* name) { return keys.contains(name); };
  const std::string quoted = "'" + path + "'";
  std::string what;
  if (has("moves"))
    what = "this is a scenario file, not a recording: run it first (pta-harness run " + quoted +
           " --out DIR) and diagnose the run's DIR/signals.csv or DIR/frames.log";
  else if (has("maps"))
    what = "this is a plant file, not a recording: give it as --plant, and a recording (a run's signals.csv or "
           "frames.log, a rig's CSV or candump log) as the first argument";
  else if (has("gains"))
    what = "this is a controller file, not a recording: run a scenario with it (pta-harness run) and diagnose the "
           "run's signals.csv or frames.log";
  else if (has("geometries")) what = "this is a qualification file, not a recording: it is for pta-harness qualify";
  else
    what = "a YAML file, not a recording: a recording is a CSV (t_s, v, z_m, p_rel_Pa) or a frame log (candump, "
           "ASC, TRC)";
  throw RecordingError(path + ": " + what);
}

} // namespace

RecordingFile read_recording(const std::string& path, const std::string& interface) {
  const auto open = [&path] {
    try {
      return file::open_input(path);
    } catch (const std::runtime_error& e) {
      throw RecordingError(e.what());
    }
  };
  common::FileInput in = open();
  std::string first, content; // the first line that is not blank, and the first that is not a comment either
  for (std::string line; content.empty() && std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (first.empty()) first = line;
    if (!line.starts_with('#')) content = line;
  }
  in.clear();
  in.seekg(0);
  if (looks_like_yaml(content)) refuse_yaml(path, in);
  // Told by content: a frame log of a tool this program reads, else the CSV of a run or a rig's own logger.
  if (protocol::FrameLogReader::tell(first)) {
    FrameLogContent content;
    diagnose::Recording recording = read_frame_log_recording(path, in, interface, content);
    return {std::move(recording), std::move(content)};
  }
  if (!interface.empty())
    throw RecordingError(path + ": --interface " + interface + " is for frame logs; this is a CSV recording");
  return {read_csv_recording(path), std::nullopt};
}

} // namespace pta::harness
