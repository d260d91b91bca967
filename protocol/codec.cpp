#include "protocol/codec.hpp"

namespace pta::protocol {

const char* to_string(DecodeStatus status) {
  switch (status) {
  case DecodeStatus::ok: return "ok";
  case DecodeStatus::wrong_id: return "wrong id";
  case DecodeStatus::wrong_length: return "wrong length";
  case DecodeStatus::out_of_range: return "value out of range";
  }
  return "?";
}

bool pack(const MessageSpec& spec, const double* values, CanFrame& frame) {
  std::uint64_t bits = 0;
  for (size_t k = 0; k < spec.signals.size(); ++k)
    if (!detail::pack_signal(spec.signals[k], values[k], bits)) return false;
  detail::set_payload(spec, bits, frame);
  return true;
}

DecodeStatus unpack(const MessageSpec& spec, const CanFrame& frame, double* values) {
  if (frame.id != spec.id || frame.extended) return DecodeStatus::wrong_id;
  if (frame.dlc != spec.dlc) return DecodeStatus::wrong_length;
  const std::uint64_t bits = detail::to_bits(frame);
  DecodeStatus status = DecodeStatus::ok;
  for (size_t k = 0; k < spec.signals.size(); ++k)
    if (!detail::unpack_signal(spec.signals[k], bits, values[k])) status = DecodeStatus::out_of_range;
  return status;
}

const MessageSpec* find_message(std::uint32_t id) {
  for (const MessageSpec* spec : all_messages)
    if (spec->id == id) return spec;
  return nullptr;
}

bool sent_by(std::uint32_t id, std::string_view node) {
  const MessageSpec* spec = find_message(id);
  return spec != nullptr && node == spec->sender;
}

CounterStatus CounterCheck::check(std::uint8_t counter) {
  const int previous = last;
  last = counter;
  if (previous < 0) return CounterStatus::first;
  const int step = (counter - previous + 256) % 256;
  if (step == 1) return CounterStatus::in_sequence;
  if (step == 0) return CounterStatus::repeated;
  missed = step - 1;
  return CounterStatus::jumped;
}

} // namespace pta::protocol
