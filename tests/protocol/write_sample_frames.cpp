// Writes random in-range frames of every DBC message as a candump log, and the values the codec encoded as CSV
// (line, message, signal, value), for an independent decoder to compare.

#include "protocol/codec.hpp"
#include "protocol/log/candump_log.hpp"

#include <cstdio>
#include <random>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: write_sample_frames LOG CSV\n");
    return 2;
  }
  using namespace pta::protocol;
  LogWriter log(argv[1], "vcan0");
  std::FILE* csv = std::fopen(argv[2], "w");
  if (csv == nullptr) return 1;
  std::fprintf(csv, "line,message,signal,value\n");
  std::mt19937 random(11);
  int line = 0;
  for (int round = 0; round < 25; ++round)
    for (const MessageSpec* spec : all_messages) {
      std::vector<double> values;
      for (const SignalSpec& s : spec->signals)
        values.push_back(s.is_float ? std::uniform_real_distribution<double>(-1e3, 1e3)(random)
                                    : std::uniform_real_distribution<double>(s.minimum, s.maximum)(random));
      CanFrame frame;
      if (!pack(*spec, values.data(), frame)) return 1;
      std::vector<double> encoded(values.size());
      (void)unpack(*spec, frame, encoded.data()); // what the frame carries after rounding
      log.write(0.001 * line, frame);
      for (size_t k = 0; k < values.size(); ++k)
        std::fprintf(csv, "%d,%s,%s,%.17g\n", line, spec->name, spec->signals[k].name, encoded[k]);
      ++line;
    }
  std::fclose(csv);
  log.close();
  if (!log.error().empty()) return 1;
  return 0;
}
