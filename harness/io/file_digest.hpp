#pragma once
// The SHA-256 of a file's bytes, so that a result names exactly which scenario text produced it.

#include <string>
#include <string_view>

namespace pta::harness {

/// 64 lower-case hex digits (OpenSSL's SHA-256).
[[nodiscard]] std::string sha256_hex(std::string_view bytes);

} // namespace pta::harness
