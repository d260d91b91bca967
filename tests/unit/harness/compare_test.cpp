// pta-harness compare's judgement of one testcase: what counts as worse in B.

#include "harness/compare/compare.hpp"
#include "harness/report/readable.hpp"

#include <gtest/gtest.h>

namespace pta::harness {
namespace {

using json = nlohmann::ordered_json;

json testcase(const std::string& status) { return {{"name", "move 1: max_tracking_error"}, {"status", status}}; }
json check(double value, json limit) {
  return {{"name", "move 1: max_tracking_error"}, {"value", value}, {"unit", "m"}, {"limit", std::move(limit)}};
}

TEST(Compare, AValueMovedTowardItsLimitBeyondTheToleranceIsWorse) {
  const json passed = testcase("passed");
  const json a = check(7e-6, {{"below", 2e-5}}), b = check(8e-6, {{"below", 2e-5}});
  const CaseComparison strict = compare_case(&passed, &a, &passed, &b, 0.0);
  EXPECT_TRUE(strict.worse) << strict.verdict;
  ASSERT_TRUE(strict.toward_limit);
  EXPECT_NEAR(*strict.toward_limit, 0.05, 1e-12); // 1 um of a 20 um limit
  EXPECT_FALSE(compare_case(&passed, &a, &passed, &b, 0.05).worse);
  EXPECT_TRUE(compare_case(&passed, &a, &passed, &b, 0.049).worse);
  const CaseComparison back = compare_case(&passed, &b, &passed, &a, 0.0);
  EXPECT_FALSE(back.worse);
  EXPECT_EQ(back.verdict, "better: 5 % of its limit away from it");
}

TEST(Compare, ARangesNearerEndAndALowerBoundJudgeTheirOwnDirection) {
  const json passed = testcase("passed");
  const json range = {{"at_least", 0.015}, {"at_most", 0.0275}};
  // 26 -> 27 mm nears the upper end by 1 mm of a 12.5 mm wide range; 16 -> 15.5 mm nears the lower end.
  const json a = check(0.026, range), b = check(0.027, range);
  EXPECT_NEAR(*compare_case(&passed, &a, &passed, &b, 0.0).toward_limit, 0.08, 1e-12);
  const json low_a = check(0.016, range), low_b = check(0.0155, range);
  EXPECT_TRUE(compare_case(&passed, &low_a, &passed, &low_b, 0.0).worse);
  const json more = check(0.003, {{"at_least", 7e-4}}), less = check(0.002, {{"at_least", 7e-4}});
  EXPECT_TRUE(compare_case(&passed, &more, &passed, &less, 0.0).worse);
  EXPECT_FALSE(compare_case(&passed, &less, &passed, &more, 0.0).worse);
}

TEST(Compare, ATestcaseThatStopsPassingOrGoesMissingIsWorseWhateverItsValue) {
  const json passed = testcase("passed"), failed = testcase("failed"), skipped = testcase("skipped");
  const json a = check(7e-6, {{"below", 2e-5}});
  EXPECT_TRUE(compare_case(&passed, &a, &failed, &a, 1.0).worse);
  EXPECT_TRUE(compare_case(&passed, &a, &skipped, nullptr, 1.0).worse);
  const CaseComparison missing = compare_case(&passed, &a, nullptr, nullptr, 1.0);
  EXPECT_TRUE(missing.worse);
  EXPECT_EQ(missing.status_b, "absent");
  EXPECT_FALSE(compare_case(nullptr, nullptr, &passed, &a, 0.0).worse) << "new in B";
  EXPECT_FALSE(compare_case(&failed, &a, &passed, &a, 0.0).worse);
  // A yes-or-no check has no room to its limit: only its verdict counts.
  const json yes = check(0.124, {{"expected", true}}), all = check(1.0, {{"expected", true}});
  const CaseComparison saturated = compare_case(&passed, &yes, &passed, &all, 0.0);
  EXPECT_FALSE(saturated.worse);
  EXPECT_FALSE(saturated.toward_limit);
  EXPECT_EQ(saturated.verdict, "changed");
}

TEST(Compare, ValuesReadInThePrefixOfTheirScale) {
  EXPECT_EQ(readable_value(7e-6, "m", 2e-5), "7 um");
  EXPECT_EQ(readable_value(0.018293, "m", 0.018293), "18.29 mm");
  EXPECT_EQ(readable_value(18066, "Pa", 44293), "18.07 kPa");
  EXPECT_EQ(readable_value(40, "Pa", 40), "40 Pa");
  EXPECT_EQ(readable_value(0.012, "s", 0.25), "12 ms");
  EXPECT_EQ(readable_value(0.744, "1", 1), "0.744");
}

} // namespace
} // namespace pta::harness
