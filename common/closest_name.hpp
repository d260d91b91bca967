#pragma once
// "Did you mean ...?": the name a slip was most likely meant to be, for a command, a file's field or a check.

#include <algorithm>
#include <string>
#include <vector>

namespace pta::common {

/// Levenshtein distance: the fewest insertions, deletions and replacements of a letter that turn `a` into `b`.
[[nodiscard]] inline size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// Of `names`, the one `name` is most likely a slip of: at most a third of its letters (and at least one) apart by
/// edits; empty: none is, or `name` is one of them.
[[nodiscard]] inline std::string closest_name(const std::string& name, const std::vector<std::string>& names) {
  const size_t allowed = std::max<size_t>(1, name.size() / 3);
  std::string best;
  size_t best_distance = allowed + 1;
  for (const std::string& candidate : names) {
    const size_t distance = edit_distance(name, candidate);
    if (distance == 0) return {};
    if (distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

} // namespace pta::common
