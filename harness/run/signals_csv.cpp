#include "harness/run/signals_csv.hpp"

#include "common/text_digits.hpp"
#include "protocol/codec.hpp"
#include "protocol/log/candump_log.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace pta::harness {
namespace {

using namespace protocol;
using namespace common;

/// `value` with `decimals` digits after the point at `out` (at most 24 characters); returns the end. By hand, the
/// number of decimals a constant so that splitting off the fraction needs no division: a sweep writes a row of 14
/// numbers per emulated ms, and to_chars with a precision costs more than the run it records. A value beyond 2^51
/// units (no signal of a sane run) is written in its shortest exact form, 1e+300 rather than 301 digits.
template <int decimals>
char* put_fixed(char* out, double value) {
  constexpr std::uint64_t divisor = power_of_ten<decimals>;
  const double scaled = value * static_cast<double>(divisor);
  if (!(std::abs(scaled) < 0x1p51)) return std::to_chars(out, out + 24, value).ptr;
  const std::int64_t signed_units = round_half_away_to_integer(scaled); // |scaled| < 2^51
  if (signed_units < 0) *out++ = '-';
  const auto units = static_cast<std::uint64_t>(signed_units < 0 ? -signed_units : signed_units);
  out = put_decimal(out, units / divisor);
  if constexpr (decimals == 0) {
    return out;
  } else {
    *out++ = '.';
    static_assert(divisor <= 1'000'000'000, "the fraction's arithmetic is 32-bit");
    return put_decimal_digits<decimals>(out, static_cast<std::uint32_t>(units % divisor));
  }
}

/// The decimals that write every value of a decoded signal exactly: the fewest whose unit divides the signal's step
/// (1e-6 m: 6, 5e-7 kg/s: 7, 2 Pa: 0; the DBC's offsets are 0). A step no power of ten divides (the spool's
/// 1/32767) gets the decimals that resolve a thirtieth of it.
template <class M>
constexpr int csv_decimals(double M::*field) {
  const auto& fields = protocol::Message<M>::fields;
  const size_t k = static_cast<size_t>(std::find(fields.begin(), fields.end(), field) - fields.begin());
  const double step = std::abs(protocol::Message<M>::spec.signals[k].factor);
  double scale = 1.0;
  for (int d = 0; d < 9; ++d, scale *= 10.0) {
    const double units = step * scale, nearest = static_cast<double>(static_cast<std::int64_t>(units + 0.5));
    if (nearest >= 1.0 && std::abs(units - nearest) <= 1e-9 * units) return d;
    if (units >= 30.0) return d;
  }
  return 9;
}

/// A column's text for its last value: the controller's status changes at 500 Hz and a rest repeats its reference,
/// so a value is often the one of the row above, and its text is copied rather than formatted again.
template <int decimals>
class ColumnText {
public:
  /// The text of `value` at `out` (room for 32 characters); returns the end.
  char* put(char* out, double value) {
    if (!(value == value_)) { // NaN never equals: the first value is formatted, and a NaN every time
      value_ = value;
      size_ = static_cast<size_t>(put_fixed<decimals>(text_.data(), value) - text_.data());
    }
    std::memcpy(out, text_.data(), text_.size()); // a fixed-size copy is a few moves
    return out + size_;
  }

private:
  double value_ = NAN;
  std::array<char, 32> text_{};
  size_t size_ = 0;
};

constexpr std::string_view header = "t_s,y_d_m,z_m,x3_d_Pa,p_rel_Pa,u_ff_kg_per_s,u_fb_kg_per_s,u_kg_per_s,"
                                    "u_min_kg_per_s,u_max_kg_per_s,v,integrator_Pa,saturated,watchdog\n";
constexpr size_t longest_row = 14 * 64; // room for any row
constexpr size_t buffer_size = 1 << 16; // rows are formatted here and written a buffer at a time

} // namespace

/// The decoded columns as exact as their frames carry them, no digit more; t to the period; u as exact as u_ff and
/// u_fb; u_min and u_max, computed on the controller's model, to 1e-8 kg/s.
struct SignalsCsv::Columns {
  ColumnText<3> t;
  ColumnText<csv_decimals(&ControllerStatusA::reference_position)> y_d;
  ColumnText<csv_decimals(&Sensor::position)> z;
  ColumnText<csv_decimals(&ControllerStatusA::pressure_reference)> x3_d;
  ColumnText<csv_decimals(&Sensor::pressure)> p_rel;
  ColumnText<csv_decimals(&ControllerStatusB::feedforward_flow)> u_ff, u;
  ColumnText<csv_decimals(&ControllerStatusB::feedback_flow)> u_fb;
  ColumnText<8> u_min, u_max;
  ColumnText<csv_decimals(&ValveCommand::spool_position)> v;
  ColumnText<csv_decimals(&ControllerStatusB::integrator_pressure)> integrator;
};

SignalsCsv::SignalsCsv(const std::string& path, common::Encoding encoding)
    : path_(path), file_(path, encoding), columns_(std::make_unique<Columns>()), buffer_(buffer_size) {
  used_ = static_cast<size_t>(std::copy(header.begin(), header.end(), buffer_.data()) - buffer_.data());
}

SignalsCsv::~SignalsCsv() { flush(); }

void SignalsCsv::add(const TraceRow& r) {
  if (buffer_.size() - used_ < longest_row) flush();
  char* out = buffer_.data() + used_;
  const auto field = [&out](auto& column, double value) {
    out = column.put(out, value);
    *out++ = ',';
  };
  Columns& c = *columns_;
  field(c.t, r.t);
  field(c.y_d, r.y_d);
  field(c.z, r.z);
  field(c.x3_d, r.x3_d);
  field(c.p_rel, r.p_rel);
  field(c.u_ff, r.u_ff);
  field(c.u_fb, r.u_fb);
  field(c.u, r.u_ff + r.u_fb);
  field(c.u_min, r.u_min);
  field(c.u_max, r.u_max);
  field(c.v, r.v);
  field(c.integrator, r.integrator);
  *out++ = r.saturated ? '1' : '0';
  *out++ = ',';
  *out++ = r.watchdog ? '1' : '0';
  *out++ = '\n';
  used_ = static_cast<size_t>(out - buffer_.data());
}

void SignalsCsv::flush() {
  file_.append({buffer_.data(), used_});
  used_ = 0;
}

void SignalsCsv::close() {
  flush();
  file_.finish();
}

} // namespace pta::harness
