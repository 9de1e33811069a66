// The JSON reader (io/json_read.hpp) against RFC 8259: the values of a document written by
// hand come back, what winglbm's own writer (io/json.hpp) writes reads back the same, and text
// that the RFC's grammar refuses is refused with its line and column.
#include <gtest/gtest.h>

#include <string>

#include "winglbm/io/json.hpp"
#include "winglbm/io/json_read.hpp"

using namespace winglbm;
using K = json::Value::Kind;

TEST(JsonRead, ValuesOfAHandWrittenDocument) {
  const json::Value v = json::parse(
      " {\"a\": [1, -2.5e3, 0.125], \"s\": \"x\\\"y\\\\z\\n\\u0041\", \"t\": true, \"f\": false,\n"
      "  \"n\": null, \"o\": {}, \"e\": []}\n");
  ASSERT_EQ(v.kind, K::object);
  ASSERT_EQ(v.keys.size(), 7u);
  const json::Value* a = v.find("a");
  ASSERT_TRUE(a && a->kind == K::array && a->items.size() == 3);
  EXPECT_EQ(a->items[0].number, 1.0);
  EXPECT_EQ(a->items[1].number, -2500.0);
  EXPECT_EQ(a->items[2].number, 0.125);
  EXPECT_EQ(v.find("s")->string, "x\"y\\z\nA");
  EXPECT_TRUE(v.find("t")->boolean);
  EXPECT_EQ(v.find("f")->kind, K::boolean);
  EXPECT_FALSE(v.find("f")->boolean);
  EXPECT_EQ(v.find("n")->kind, K::null);
  EXPECT_EQ(v.find("o")->kind, K::object);
  EXPECT_TRUE(v.find("e")->items.empty());
  EXPECT_EQ(v.find("missing"), nullptr);
}

TEST(JsonRead, ReadsBackWhatTheWriterWrites) {
  const std::string name = "tab\there \"quoted\" \x01";
  const double x = 0.1 + 0.2;  // 17 digits: the same double back
  const std::string text =
      json::Object().add("name", json::quote(name)).add("x", json::number(x)).block_text(0);
  const json::Value v = json::parse(text);
  EXPECT_EQ(v.find("name")->string, name);
  EXPECT_EQ(v.find("x")->number, x);
}

TEST(JsonRead, RefusesWhatIsNotJsonNamingLineAndColumn) {
  const char* bad[] = {"{\"a\": 1,}", "{\"a\" 1}", "[1 2]",   "01",       "1.",
                       "+1",          "nan",       "'a'",     "\"a\tb\"", "[1] x",
                       "{\"a\": [",   "",          "\"\\x\"", "1e",       "\"\\u12g4\""};
  for (const char* text : bad) EXPECT_THROW(json::parse(text), json::ParseError) << text;
  try {
    json::parse("{\n  \"a\": 1,\n  \"b\": oops\n}");
    FAIL() << "accepted a bare word";
  } catch (const json::ParseError& e) {
    EXPECT_STREQ(e.what(), "line 3, column 8: expected a JSON value");
  }
}
