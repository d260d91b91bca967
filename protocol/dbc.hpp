#pragma once
// A reader for the subset of the DBC format that protocol/pta.dbc uses (docs/background.md section 6): messages (BO_),
// signals (SG_, little-endian only), comments (CM_ BO_, CM_ SG_), value tables (VAL_), cycle times (BA_
// "GenMsgCycleTime") and float signals (SIG_VALTYPE_). The build turns pta.dbc into pta_frames.hpp with it, so the
// codec's constants come from the DBC.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pta::protocol::dbc {

struct Signal {
  std::string name;
  int start_bit = 0; ///< LSB position, bit b of byte k is k*8 + b
  int length = 0;    ///< bits, 1..64
  bool is_signed = false;
  bool is_float = false; ///< IEEE single (32 bits), from SIG_VALTYPE_ ... : 1
  double factor = 1.0, offset = 0.0;
  double minimum = 0.0, maximum = 0.0; ///< physical range
  std::string unit;
  std::string comment;
  /// VAL_: the named raw values, in the DBC's order; empty for a signal that is a number.
  std::vector<std::pair<std::int64_t, std::string>> values;
};

struct Message {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 8;
  std::string sender;
  std::string comment;
  int cycle_time_ms = 0; ///< GenMsgCycleTime, ms; 0: sent on events
  std::vector<Signal> signals;
};

/// "DBC:LINE: what is wrong".
class DbcError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Parses DBC text; `name` stands for the file in messages. Refuses big-endian signals, overlapping or
/// out-of-frame bits, and duplicate IDs or names.
[[nodiscard]] std::vector<Message> parse(const std::string& text, const std::string& name);
[[nodiscard]] std::vector<Message> load(const std::string& path);

} // namespace pta::protocol::dbc
