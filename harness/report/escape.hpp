#pragma once
// The one way a string from a file, a frame or a path enters a generated file: HTML, XML and SVG text through
// `escape`, a CSV field through `csv_field`; and the one rule for a name from a file that becomes a folder or a
// field (scenario, qualification and geometry names).

#include <string>
#include <string_view>

namespace pta::harness {

/// Text for HTML, XML and SVG, in element content and in quoted attributes: &, <, >, " and ' escaped.
[[nodiscard]] std::string escape(std::string_view text);
/// A CSV field (RFC 4180): as it is when it holds no comma, quote, CR or LF, else quoted with its quotes doubled.
[[nodiscard]] std::string csv_field(std::string_view text);

/// A name that is one path component and nothing else: letters, digits, '_', '-' and '.', not empty, not beginning with
/// '.' (no ".", "..", "..." or hidden file).
[[nodiscard]] bool is_plain_name(std::string_view name);
/// The rule `name` breaks, for the file's error message.
[[nodiscard]] std::string plain_name_rule(std::string_view name);

} // namespace pta::harness
