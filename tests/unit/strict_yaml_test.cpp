// The YAML reader under the set-up files: what YAML means is read (flow and block style, anchors, nulls, numbers,
// booleans), and what is not valid YAML or not the field's kind is refused naming the file, the field and the rule.

#include "model/file/strict_yaml.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace pta::file {
namespace {

std::string refusal(const std::string& text, const std::function<void(YamlMap&)>& read) {
  try {
    YamlMap map = YamlMap::load_text(text, "test.yaml");
    read(map);
  } catch (const FileError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(StrictYaml, BlockAndFlowStylesReadTheSame) {
  YamlMap block = YamlMap::load_text("a: 1.5\nlist:\n  - 1\n  - -2e3\ninner:\n  name: x y\n", "block.yaml");
  YamlMap flow = YamlMap::load_text("{a: 1.5, list: [1, -2e3], inner: {name: 'x y'}}", "flow.yaml");
  for (YamlMap* map : {&block, &flow}) {
    EXPECT_EQ(map->number("a"), 1.5);
    EXPECT_EQ(map->numbers("list"), (std::vector<double>{1.0, -2000.0}));
    YamlMap inner = map->map("inner");
    EXPECT_EQ(inner.text("name"), "x y");
    EXPECT_EQ(inner.path_of("name"), "inner.name");
    EXPECT_NO_THROW(map->finish());
  }
}

TEST(StrictYaml, NumbersAreYamlsDecimalsAndNothingElse) {
  YamlMap map = YamlMap::load_text("a: +1.5\nb: .5\nc: 7\nd: '2.5'\ne: 1e-3\n", "n.yaml");
  EXPECT_EQ(map.number("a"), 1.5);
  EXPECT_EQ(map.number("b"), 0.5);
  EXPECT_EQ(map.integer("c"), 7);
  EXPECT_EQ(map.number("d"), 2.5); // a quoted number is a number too
  EXPECT_EQ(map.number("e"), 1e-3);
  for (const char* bad : {"inf", "nan", "0x10", "1.5 m", "+-1", "1e", "--1", "abc", "[1]"})
    EXPECT_NE(refusal(std::string("v: ") + bad, [](YamlMap& m) { (void)m.number("v"); })
                  .find("test.yaml: v: must be a number"),
              std::string::npos)
        << bad;
  EXPECT_NE(refusal("v: .inf", [](YamlMap& m) { (void)m.number("v"); }).find("v: must be finite"), std::string::npos);
  EXPECT_NE(refusal("v: -.INF", [](YamlMap& m) { (void)m.number("v"); }).find("v: must be finite"), std::string::npos);
}

TEST(StrictYaml, NullIsAbsentAndAFallbackApplies) {
  YamlMap map = YamlMap::load_text("a:\nb: ~\nc: null\nd: ''\n", "null.yaml");
  EXPECT_FALSE(map.has("a"));
  EXPECT_FALSE(map.has("b"));
  EXPECT_EQ(map.number("c", 4.0), 4.0);
  EXPECT_TRUE(map.has("d")); // a quoted empty text is a value
  EXPECT_EQ(map.text("d"), "");
  EXPECT_NE(refusal("a:\n", [](YamlMap& m) { (void)m.number("a"); }).find("a: missing (required)"), std::string::npos);
}

TEST(StrictYaml, AnAliasIsItsAnchorsValue) {
  YamlMap map = YamlMap::load_text("base: &range [0.005, 0.065]\ncopy: *range\n", "alias.yaml");
  EXPECT_EQ(map.interval("copy"), std::make_pair(0.005, 0.065));
  EXPECT_NE(refusal("a: *nowhere\n", [](YamlMap&) {}).find("not valid YAML"), std::string::npos);
  // Each level ten aliases of the one before: 10^9 values from 300 bytes, refused at the fifth level.
  std::string laughs = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    laughs += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", *l" : "*l") + std::to_string(level - 1);
    laughs += "]\n";
  }
  EXPECT_NE(refusal(laughs, [](YamlMap&) {}).find("more than 100000 values (aliases expanding?) at line 5"),
            std::string::npos);
}

TEST(StrictYaml, BooleansReadAsYamlWritesThem) {
  YamlMap map = YamlMap::load_text("a: true\nb: False\nc: yes\nd: off\ne: 1\n", "b.yaml");
  EXPECT_TRUE(map.boolean("a"));
  EXPECT_FALSE(map.boolean("b"));
  EXPECT_TRUE(map.boolean("c"));
  EXPECT_FALSE(map.boolean("d"));
  EXPECT_NE(refusal("e: 1\n", [](YamlMap& m) { (void)m.boolean("e"); }).find("e: must be true or false"),
            std::string::npos);
}

TEST(StrictYaml, ListsOfMappingsAreReadItemByItem) {
  YamlMap map = YamlMap::load_text("moves:\n  - {at: 1}\n  - {at: 2}\n  - 3\n", "items.yaml");
  EXPECT_TRUE(map.has_item("moves", 1));
  EXPECT_FALSE(map.has_item("moves", 3));
  EXPECT_EQ(map.item("moves", 1).number("at"), 2.0);
  EXPECT_NE(refusal("moves:\n  - 3\n", [](YamlMap& m) { (void)m.item("moves", 0); })
                .find("moves[0]: must be a mapping of fields"),
            std::string::npos);
  EXPECT_NE(refusal("moves: 3\n", [](YamlMap& m) { (void)m.has_item("moves", 0); }).find("moves: must be a list"),
            std::string::npos);
}

TEST(StrictYaml, BrokenYamlIsRefusedWithItsLine) {
  EXPECT_NE(refusal("a: 1\nb: [1, 2\n", [](YamlMap&) {}).find("test.yaml: not valid YAML"), std::string::npos);
  EXPECT_NE(refusal("a: 1\n  b: 2\n", [](YamlMap&) {}).find("at line 2"), std::string::npos);
  EXPECT_NE(refusal("a: 1\nb: 2\na: 3\n", [](YamlMap&) {}).find("the key 'a' appears twice, at line 3"),
            std::string::npos);
  EXPECT_NE(refusal("[1, 2]\n", [](YamlMap&) {}).find("test.yaml: must be a mapping of fields"), std::string::npos);
  EXPECT_NE(refusal("", [](YamlMap&) {}).find("must be a mapping of fields"), std::string::npos);
  EXPECT_NE(refusal("? [1]\n: 2\n", [](YamlMap&) {}).find("a key must be text"), std::string::npos);
  EXPECT_NE(refusal("a: " + std::string(100000, '['), [](YamlMap&) {}).find("nested deeper than 64 levels"),
            std::string::npos);
}

TEST(StrictYaml, AFieldNoAccessorAskedForIsRefused) {
  EXPECT_NE(refusal("a: 1\nextra: 2\n",
                    [](YamlMap& m) {
                      (void)m.number("a");
                      m.finish();
                    })
                .find("test.yaml: extra: unknown field"),
            std::string::npos);
}

TEST(StrictYaml, AMisspeltFieldIsAskedAboutWhereItStands) {
  // A required field written with a slip: the slip is named, not the field as missing.
  EXPECT_EQ(refusal("sweep: {each_moves: []}\n", [](YamlMap& m) { (void)m.map("sweep").numbers("each_move"); }),
            "test.yaml: sweep.each_moves: unknown field (did you mean 'each_move'?)");
  // An optional field written with a slip: finish() asks, since the reader asked for the field and found none.
  EXPECT_EQ(refusal("a: 1\ndescripton: x\n",
                    [](YamlMap& m) {
                      (void)m.number("a");
                      (void)m.text("description", "");
                      m.finish();
                    }),
            "test.yaml: descripton: unknown field (did you mean 'description'?)");
  // Far from every field: no question, and a field missing outright is missing.
  EXPECT_EQ(refusal("a: 1\nfrobnicate: 2\n",
                    [](YamlMap& m) {
                      (void)m.number("a");
                      (void)m.text("description", "");
                      m.finish();
                    }),
            "test.yaml: frobnicate: unknown field");
  EXPECT_EQ(refusal("a: 1\n", [](YamlMap& m) { (void)m.number("below"); }), "test.yaml: below: missing (required)");
}

} // namespace
} // namespace pta::file
