#pragma once
// The candidate extensions of the nominal model: the effects declared in emulator/conditions.hpp with a search, each
// with the range the fit searches and what shows it.

#include <span>
#include <string>
#include <string_view>

namespace pta::diagnose {

struct Candidate {
  std::string_view effect;         ///< its declaration's name: a condition, as in a plant file's effects
  std::string_view unit;           ///< its declaration's unit
  double lower = 0.0, upper = 0.0; ///< the range searched, in that unit
  bool logarithmic = false;        ///< searched over log(value): a time constant
  std::string_view refines;        ///< a candidate that must be a cause first (Stribeck behind Coulomb); empty: none
  std::string_view signature;      ///< what gives it away in the residuals
  std::string_view excited_by;     ///< what a recording must contain to show it
  std::string_view doc;            ///< its declaration's line
};

[[nodiscard]] std::span<const Candidate> candidates();
[[nodiscard]] const Candidate* candidate_named(std::string_view effect);
/// The names, comma-separated, for messages.
[[nodiscard]] std::string candidate_list();

/// A pair the data of some excitation cannot tell apart, and the excitation that does (docs/diagnosis.md).
struct ConfoundedPair {
  std::string_view first, second;
  std::string_view separated_by;
};
[[nodiscard]] std::span<const ConfoundedPair> confounded_pairs();
/// What separates a and b: the documented pair's excitation, or a general advice.
[[nodiscard]] std::string separation_of(std::string_view a, std::string_view b);

/// docs/diagnosis.md's tables of the candidates and of the confounded pairs, in Markdown, from these tables and the
/// quantities' declarations (tests/unit/diagnose_test.cpp keeps the docs equal to it).
[[nodiscard]] std::string candidates_markdown();

} // namespace pta::diagnose
