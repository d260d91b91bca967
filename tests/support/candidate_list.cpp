// pta-test-candidates: the diagnosis candidates that tests hide alone, as their declarations give them
// (emulator/conditions.hpp), for tests/integration/diagnosis: `--names` one name a line (ctest makes one
// diagnosis.finds_NAME test of each), else one JSON object a line with the off value and the test magnitudes.
#include "common/text_digits.hpp"
#include "emulator/conditions.hpp"

#include <cstdio>
#include <string_view>

int main(int argc, char** argv) {
  const bool names_only = argc == 2 && std::string_view(argv[1]) == "--names";
  if (argc > 2 || (argc == 2 && !names_only)) {
    std::fprintf(stderr, "usage: pta-test-candidates [--names]\n");
    return 2;
  }
  for (const pta::emulator::Declaration& d : pta::emulator::declarations) {
    const pta::model::Quantity& q = d.quantity;
    const pta::model::Tested& t = q.search.tested;
    if (!q.is_candidate() || t.empty()) continue;
    if (names_only) std::printf("%.*s\n", static_cast<int>(q.name.size()), q.name.data());
    else
      std::printf("{\"name\": \"%.*s\", \"nominal\": %s, \"lowest\": %s, \"highest\": %s, \"either_sign\": %s}\n",
                  static_cast<int>(q.name.size()), q.name.data(), pta::common::exact_text(q.nominal).c_str(),
                  pta::common::exact_text(t.lowest).c_str(), pta::common::exact_text(t.highest).c_str(),
                  t.either_sign ? "true" : "false");
  }
  return 0;
}
