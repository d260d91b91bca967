// The reports' building blocks (harness/escape, harness/file_digest, harness/html_page,
// harness/svg_plot): text from files escaped
// wherever it lands, names that become folders held to one rule, and plots that keep what the full-rate data shows.

#include "harness/escape.hpp"
#include "harness/file_digest.hpp"
#include "harness/html_page.hpp"
#include "harness/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

namespace pta::harness {
namespace {

/// The y pixel coordinates of every point of the series paths.
std::vector<double> path_ys(const std::string& svg) {
  std::vector<double> ys;
  const std::regex point(R"([ML](-?[0-9.]+) (-?[0-9.]+))");
  const size_t from = svg.find("class=\"series\"");
  const std::string paths = svg.substr(from == std::string::npos ? svg.size() : from);
  for (auto it = std::sregex_iterator(paths.begin(), paths.end(), point); it != std::sregex_iterator(); ++it)
    ys.push_back(std::stod((*it)[2]));
  return ys;
}

TEST(Escape, MarkupAndCsvFieldsCarryTheirTextAndNothingElse) {
  EXPECT_EQ(escape("a'<b>\"&"), "a&#39;&lt;b&gt;&quot;&amp;");
  EXPECT_EQ(csv_field("plain-name"), "plain-name");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"x\"\nnext"), "\"say \"\"x\"\"\nnext\"");
}

TEST(Escape, APlainNameIsOnePathComponent) {
  for (const char* name : {"paper_fig7", "200x400", "v1.2-rc"}) EXPECT_TRUE(is_plain_name(name)) << name;
  for (const char* name : {"", ".", "..", "...", ".pta-output", "../x", "a/b", "a b", "a'b", "x\ny", "a,b", "\xc3\xa9"})
    EXPECT_FALSE(is_plain_name(name)) << name;
}

TEST(SvgPlot, AOneSampleSpikeAmongAHundredThousandIsDrawn) {
  plot::Series s;
  for (int k = 0; k < 100000; ++k) {
    s.x.push_back(k * 1e-3);
    s.y.push_back(k == 61234 ? 1.0 : 0.0);
  }
  plot::Figure figure;
  figure.panels.push_back({"t [s]", "y", {s}, std::pair{0.0, 1.0}, {}, {}});
  const std::string svg = plot::svg(figure);
  const std::vector<double> ys = path_ys(svg);
  ASSERT_FALSE(ys.empty());
  EXPECT_LT(ys.size(), 4000u) << "at most two points of each pixel column";
  const double top = *std::min_element(ys.begin(), ys.end()), bottom = *std::max_element(ys.begin(), ys.end());
  EXPECT_GT(bottom - top, 150.0) << "the spike reaches the top of the panel";
}

TEST(SvgPlot, TextFromDataIsEscapedAndNaNBreaksTheLine) {
  plot::Series s{"</svg><script>alert(1)</script>",
                 {0.0, 1.0, 2.0, 3.0},
                 {0.0, 1.0, NAN, 1.0},
                 plot::Stroke::solid,
                 plot::Mark::line,
                 1.5,
                 ""};
  plot::Figure figure;
  figure.panels.push_back({"x'\"", "y", {s}, std::nullopt, {{0.5, 1.5, "<b>"}}, {}});
  const std::string svg = plot::svg(figure);
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;/svg&gt;&lt;script&gt;"), std::string::npos);
  const size_t path = svg.find("class=\"series\"");
  const std::string d = svg.substr(svg.find("d=\"", path), svg.find("\" fill", path) - svg.find("d=\"", path));
  EXPECT_EQ(std::count(d.begin(), d.end(), 'M'), 2) << d;
}

TEST(SvgPlot, TicksAreRoundNumbersInsideTheRange) {
  EXPECT_EQ(plot::ticks(0.0, 10.0), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(plot::ticks(-1.1, 1.1), (std::vector<double>{-1.0, -0.5, 0.0, 0.5, 1.0}));
  const std::vector<double> small = plot::ticks(15.43, 26.55);
  EXPECT_EQ(small.front(), 16.0);
  EXPECT_EQ(small.back(), 26.0);
}

TEST(HtmlPage, EveryReportSharesOneHeadWithItsTitleEscaped) {
  const std::string page = html_page_start("run <script>\"x\"</script>");
  EXPECT_NE(page.find("<title>run &lt;script&gt;&quot;x&quot;&lt;/script&gt;</title>"), std::string::npos) << page;
  EXPECT_EQ(page.find("<script>"), std::string::npos);
  EXPECT_NE(page.find(".fail{"), std::string::npos) << "the verdict classes are in the one style sheet";
  EXPECT_EQ(page.substr(page.size() - 7), "<body>\n");
}

TEST(FileDigest, Sha256MatchesTheStandardsTestVectors) {
  // FIPS 180-2's examples: "abc" and the empty message.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

} // namespace
} // namespace pta::harness
