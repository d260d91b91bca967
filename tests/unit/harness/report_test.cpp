// The reports' building blocks (harness/report/escape, harness/io/file_digest, harness/report/html_page,
// harness/report/plot): text from files escaped
// wherever it lands, names that become folders held to one rule, and plots that keep what the full-rate data shows.

#include "harness/io/file_digest.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/report/plot.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

namespace pta::harness {
namespace {

/// The JSON a figure's <div> holds.
nlohmann::json figure_json(const std::string& html) {
  const std::string open = "<script type=\"application/json\">";
  const size_t from = html.find(open) + open.size();
  return nlohmann::json::parse(html.substr(from, html.find("</script>", from) - from));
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

TEST(Plot, AOneSampleSpikeAmongAHundredThousandIsKept) {
  plot::Series s;
  for (int k = 0; k < 100000; ++k) {
    s.x.push_back(k * 1e-3);
    s.y.push_back(k == 61234 ? 1.0 : 0.0);
  }
  plot::Figure figure;
  figure.panels.push_back({.x_label = "t [s]", .y_label = "y", .series = {s}, .y_range = std::pair{0.0, 1.0}});
  const nlohmann::json line = figure_json(plot::html(figure))["panels"][0]["series"][0];
  const std::vector<double> x = line["x"], y = line["y"];
  EXPECT_LE(y.size(), 2 * plot::line_columns) << "at most two points of each column";
  const auto spike = std::find(y.begin(), y.end(), 1.0);
  ASSERT_NE(spike, y.end()) << "the spike is kept";
  EXPECT_DOUBLE_EQ(x[static_cast<size_t>(spike - y.begin())], 61.234) << "at its time";
  EXPECT_DOUBLE_EQ(x.back(), 99.999) << "the line ends where the data does";
}

TEST(Plot, TextFromDataStaysInsideItsJsonStringAndNaNBreaksTheLine) {
  const std::string title = "</script><script>alert(1)</script><!--";
  plot::Series s{title, {0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, NAN, 1.0}, plot::Stroke::solid, plot::Mark::line, 1.5, ""};
  plot::Figure figure;
  figure.panels.push_back({.x_label = "x'\"", .y_label = "y", .series = {s}, .moves = {{0.5, 1.5, "<b>"}}});
  const std::string html = plot::html(figure);
  EXPECT_EQ(html.find('<', 1), html.find("<script type=")) << "no markup but the figure's own";
  EXPECT_EQ(html.find("</script>"), html.rfind("</script>")) << html;
  const nlohmann::json panel = figure_json(html)["panels"][0];
  EXPECT_EQ(panel["series"][0]["title"], title) << "the title reads back as it was";
  EXPECT_EQ(panel["x_label"], "x'\"");
  EXPECT_EQ(panel["moves"][0][2], "<b>");
  EXPECT_EQ(panel["series"][0]["y"], nlohmann::json::parse("[0, 1, null, 1]")) << "the NaN breaks the line once";
}

TEST(Plot, ValuesAreWrittenToFiveSignificantDigitsAndTheirXToTen) {
  plot::Figure figure;
  figure.panels.push_back(
      {.series = {{"", {1.0 / 3.0}, {12345.678901}, plot::Stroke::solid, plot::Mark::line_and_points, 1.5, ""}},
       .limits = {{0.0, 1.0, 2.0 / 3.0, "limit"}},
       .markers = {{0.5, -1e-7 / 3.0, "fails"}}});
  const nlohmann::json panel = figure_json(plot::html(figure))["panels"][0];
  EXPECT_EQ(panel["series"][0]["x"][0].dump(), "0.3333333333") << "x to 10 digits: a millisecond of an hour";
  EXPECT_EQ(panel["series"][0]["y"][0].dump(), "12346.0");
  EXPECT_EQ(panel["limits"][0].dump(), "[0.0,1.0,0.66667,\"limit\"]");
  EXPECT_EQ(panel["markers"][0].dump(), "[0.5,-3.3333e-08,\"fails\"]");
}

TEST(HtmlPage, EveryReportSharesOneHeadWithItsTitleEscaped) {
  const std::string page = html_page_start("run <script>\"x\"</script>");
  EXPECT_NE(page.find("<title>run &lt;script&gt;&quot;x&quot;&lt;/script&gt;</title>"), std::string::npos) << page;
  EXPECT_EQ(page.find("<script>\"x\""), std::string::npos);
  EXPECT_NE(page.find("uPlot"), std::string::npos) << "the plotting library is inlined";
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
