#pragma once
// A reader for the subset of the DBC format that protocol/pta.dbc uses (NOTES.md section 6): messages (BO_), signals
// (SG_, little-endian only), comments (CM_ BO_) and float signals (SIG_VALTYPE_). The build turns pta.dbc into
// pta_frames.hpp with it, so the codec's constants come from the DBC.

#include <cstdint>
#include <stdexcept>
#include <string>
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
};

struct Message {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 8;
  std::string sender;
  std::string comment;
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
