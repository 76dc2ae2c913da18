// manifest.json must always be valid JSON: numbers in JSON's grammar, every
// text value a JSON string, escapes for control characters, and valid UTF-8.
#include "io/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/config_tree.h"
#include "support/strict_json.h"

namespace posebudget {
namespace {

using testing::StrictJsonError;

// The checker the manifest tests rely on must itself reject what is not JSON.
TEST(StrictJson, RejectsWhatIsNotJson) {
  for (const char* bad : {"0123",
                          "+1",
                          "1.",
                          ".5",
                          "nan",
                          "inf",
                          "-",
                          "1e",
                          "[1,]",
                          "{\"a\":1,}",
                          "{\"a\":1,\"a\":2}",
                          "\"\x01\"",
                          "\"\\x\"",
                          "\"\xff\"",
                          "\"\xc0\xaf\"",
                          "\"\\ud800\"",
                          "[1] [2]",
                          "",
                          "tru",
                          "{a: 1}",
                          "'a'"}) {
    EXPECT_FALSE(StrictJsonError(bad).empty()) << bad;
  }
  for (const char* good : {"0", "-0.5e+3", "1E5", "[]", "{}", "\"\\u00e9\\ud83d\\ude00\"",
                           "{\"a\": [true, false, null, \"x\\n\"]}", "\"\xc3\xa9\xe2\x82\xac\""}) {
    EXPECT_EQ(StrictJsonError(good), "") << good;
  }
}

TEST(JsonWriter, IsJsonNumber) {
  for (const char* yes : {"0", "-0", "12", "0.25", "1e-05", "1E+300", "-3.5e2"}) {
    EXPECT_TRUE(IsJsonNumber(yes)) << yes;
  }
  for (const char* no : {"0123", "+1", "1.", ".5", "1e", "00", "-", "", " 1", "0x10", "1_000"}) {
    EXPECT_FALSE(IsJsonNumber(no)) << no;
  }
}

TEST(JsonWriter, QuoteEscapesControlCharactersAndReplacesInvalidUtf8) {
  EXPECT_EQ(JsonWriter::Quote("a\"b\\c\n\t\x01\x1f"), "\"a\\\"b\\\\c\\n\\t\\u0001\\u001f\"");
  EXPECT_EQ(JsonWriter::Quote("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // valid UTF-8 is kept
  EXPECT_EQ(JsonWriter::Quote("a\xff"
                              "b"),
            "\"a\\ufffdb\"");
  EXPECT_EQ(JsonWriter::Quote("\xc3"), "\"\\ufffd\"");                        // truncated sequence
  EXPECT_EQ(JsonWriter::Quote("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate
  for (const std::string text : {"\x80\x81", "\xf5\x80\x80\x80", "ok\x7f", "\xe2\x82"}) {
    EXPECT_EQ(StrictJsonError(JsonWriter::Quote(text)), "") << text;
  }
}

TEST(JsonWriter, NonFiniteNumbersAreNull) {
  JsonWriter json;
  json.BeginObject().Number("a", 1.5).Number("b", std::nan("")).Number("c", -HUGE_VAL).EndObject();
  EXPECT_EQ(json.str(), "{\n  \"a\": 1.5,\n  \"b\": null,\n  \"c\": null\n}\n");
}

// YAML numbers outside JSON's grammar are written as their value; quoted
// scalars and text values stay strings.
TEST(JsonWriter, ConfigToJsonIsStrictJson) {
  ConfigNode root = ParseConfigText(
      "a: 0123\nb: +1\nc: 1.\nd: .5\ne: '0123'\nf: 1e5\ng: -0\nh: [007, 2]\ni: true\nj: text\n"
      "k: \"x\\u0001\"\n",
      "t.yaml");
  ConfigNode path = ConfigNode::Scalar("0123");
  path.quoted = true;
  root.Set("files", ConfigNode::Map()).Set("robot", path);
  const std::string json = ConfigToJson(root);
  EXPECT_EQ(StrictJsonError(json), "") << json;
  EXPECT_EQ(json,
            "{\n  \"a\": 123,\n  \"b\": 1,\n  \"c\": 1,\n  \"d\": 0.5,\n  \"e\": \"0123\",\n  "
            "\"f\": 1e5,\n  \"g\": -0,\n  \"h\": [\n    7,\n    2\n  ],\n  \"i\": true,\n  \"j\": "
            "\"text\",\n  \"k\": \"x\\u0001\",\n  \"files\": {\n    \"robot\": \"0123\"\n  }\n}");
}

}  // namespace
}  // namespace posebudget
