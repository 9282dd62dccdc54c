// The located JSON parser (util/located_json.h): positions of values and keys, and syntax
// errors reported at the offending token.

#include <adaptrace/util/errors.h>
#include <adaptrace/util/located_json.h>
#include <gtest/gtest.h>

#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::BadInput;
using testing::CaseName;
using testing::ExpectLocatedError;
using testing::JsonError;
using testing::kTestFileName;
using testing::MarkedText;
using testing::RemoveMarker;

TEST(LocatedJson, RecordsPositionsOfValuesAndKeys) {
  const std::string text =
      "{\n"
      "  \"name\": \"ü\",\n"
      "\t\"list\": [1, true,\r\n"
      "     {\"deep\": null}],\n"
      "  \"ü\": -2.5e1\n"
      "}";
  const LocatedJson document = ParseLocatedJson(text, "doc.json");
  const LocatedValue& root = document.root();
  ASSERT_TRUE(root.is_object());
  EXPECT_EQ(root.location().file, "doc.json");
  EXPECT_EQ(root.position().line, 1);
  EXPECT_EQ(root.position().column, 1);

  const std::vector<LocatedMember>& members = root.members();
  ASSERT_EQ(members.size(), 3u);
  EXPECT_EQ(members[0].key, "name");
  EXPECT_EQ(members[0].key_position.line, 2);
  EXPECT_EQ(members[0].key_position.column, 3);
  EXPECT_EQ(members[0].value.position().column, 11);
  EXPECT_EQ(members[0].value.string(), "ü");

  EXPECT_EQ(members[1].key_position.line, 3);
  EXPECT_EQ(members[1].key_position.column, 2);  // a tab is one column
  const std::vector<LocatedValue>& list = members[1].value.elements();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].position().column, 11);
  EXPECT_EQ(list[1].position().column, 14);
  EXPECT_TRUE(list[1].boolean());
  EXPECT_EQ(list[2].position().line, 4);  // CR LF is one line break
  EXPECT_EQ(list[2].position().column, 6);
  const LocatedMember& deep = list[2].members()[0];
  EXPECT_EQ(deep.key_position.column, 7);
  EXPECT_EQ(deep.value.position().column, 15);
  EXPECT_TRUE(deep.value.is_null());

  // After a two-byte character the columns still count characters.
  EXPECT_EQ(members[2].key_position.line, 5);
  EXPECT_EQ(members[2].value.position().column, 8);
  EXPECT_EQ(members[2].value.number(), -25.0);
  const SourceLocation where = members[2].key_location();
  EXPECT_EQ(FormatLocation(where), "doc.json:5:3");
}

TEST(LocatedJson, SkipsByteOrderMark) {
  const LocatedJson document = ParseLocatedJson("\xEF\xBB\xBF[1, 2]", kTestFileName);
  EXPECT_EQ(document.root().position().column, 1);
  EXPECT_EQ(document.root().elements()[1].position().column, 5);
  EXPECT_NE(JsonError("\xEF\xBB\xBF[1,,]").find("test.json:1:4: error: "), std::string::npos);
}

TEST(LocatedJson, NumbersOfEveryKind) {
  const LocatedJson document =
      ParseLocatedJson("[0, -7, 18446744073709551615, 1.5e-3, 2E2, 1e308]", kTestFileName);
  const std::vector<LocatedValue>& numbers = document.root().elements();
  EXPECT_EQ(numbers[0].number(), 0);
  EXPECT_EQ(numbers[1].number(), -7);
  EXPECT_EQ(numbers[2].number(), 18446744073709551615.0);
  EXPECT_EQ(numbers[3].number(), 1.5e-3);
  EXPECT_EQ(numbers[4].number(), 200);
  EXPECT_EQ(numbers[4].position().column, 39);
  EXPECT_EQ(numbers[5].number(), 1e308);
}

TEST(LocatedJson, FindsMembersAndSuggestsKeys) {
  const LocatedJson document = ParseLocatedJson(R"({"a": 1, "b": {"c": "x"}})", kTestFileName);
  EXPECT_EQ(document.root().Find("a")->number(), 1);
  EXPECT_EQ(document.root().Find("b")->Find("c")->string(), "x");
  EXPECT_EQ(document.root().Find("z"), nullptr);
  EXPECT_EQ(ClosestMatch("radus", {"center", "radius"}), "radius");
  EXPECT_EQ(ClosestMatch("raduis", {"center", "radius"}), "radius");  // transposition
  EXPECT_EQ(ClosestMatch("Radius", {"center", "radius"}), "radius");  // case
  EXPECT_EQ(ClosestMatch("x", {"up", "eye"}), "");
  EXPECT_EQ(ClosestMatch("colour", {"center", "radius"}), "");
}

class LocatedJsonSyntaxError : public ::testing::TestWithParam<BadInput> {};

TEST_P(LocatedJsonSyntaxError, PointsAtTheProblem) {
  const MarkedText marked = RemoveMarker(GetParam().marked_text);
  ExpectLocatedError(JsonError(marked.text), marked, GetParam().keywords);
}

const BadInput kSyntaxErrors[] = {
    {"TrailingCommaInObject", "{\"a\": 1@,\n}", {"trailing comma before '}'"}},
    {"TrailingCommaInArray", "[1, 2@, ]", {"trailing comma before ']'"}},
    {"MissingComma", "{\"a\": 1\n  @\"b\": 2}", {"unexpected string", "expected ',' or '}'"}},
    {"MissingCommaInArray", "[1 @2]", {"unexpected number", "expected ',' or ']'"}},
    {"MissingColon", "{\"a\" @1}", {"expected ':'"}},
    {"DoubleComma", "[1,@,2]", {"unexpected ','", "expected a value"}},
    {"KeyNotString", "{@1: 2}", {"unexpected number", "key in double quotes"}},
    {"MismatchedBracket", "{\"a\": [1, 2@}", {"unexpected '}'", "expected ',' or ']'"}},
    {"UnterminatedString", "{\"a\": @\"abc", {"unterminated string"}},
    {"LineBreakInString", "[\"ab@\ncd\"]", {"invalid string", "control character"}},
    {"BadEscape", "[\"a\\@q\"]", {"invalid string", "backslash"}},
    {"Comment", "{\n  @// no comments\n}", {"comments are not allowed"}},
    {"SingleQuotes", "{@'a': 1}", {"double quotes"}},
    {"InvalidLiteral", "{\"a\": @tru}", {"invalid value 'tru'"}},
    {"NaN", "[@NaN]", {"'NaN'", "no NaN"}},
    {"BadNumber", "[@-]", {"invalid number"}},
    {"LeadingZero", "[0@1]", {"unexpected number"}},
    {"NumberOverflow", "{\"x\": @1e999}", {"number 1e999 is out of range"}},
    {"Empty", "@", {"unexpected end of file", "expected a value"}},
    {"OnlyWhitespace", "  \n @", {"unexpected end of file"}},
    {"Truncated", "{\"a\": [1, 2@", {"unexpected end of file"}},
    {"TextAfterValue", "{} @x", {"'x' after the JSON value"}},
    {"SecondValue", "{}\n@{}", {"unexpected '{'", "end of file after the JSON value"}},
    {"DuplicateKey", "{\"a\": 1,\n @\"a\": 2}", {"duplicate key \"a\"", "line 1, column 2"}},
    {"DuplicateNestedKey",
     "{\"x\": {\"a\": 1}, \"y\": {\"a\": 1, \"b\": 2, @\"a\": 3}}",
     {"duplicate key \"a\"", "column 23"}},
    {"ErrorAfterMultibyteText", "{\"ünïcödé\": @x}", {"invalid value 'x'"}},
    {"InvalidUtf8", "[\"a@\xff\"]", {"invalid string", "UTF-8"}},
};
INSTANTIATE_TEST_SUITE_P(All, LocatedJsonSyntaxError, ::testing::ValuesIn(kSyntaxErrors), CaseName);

TEST(LocatedJson, SameKeyInDifferentObjectsIsFine) {
  EXPECT_NO_THROW(
      ParseLocatedJson(R"([{"a": 1}, {"a": 2}, {"b": {"a": 3}, "a": 4}])", kTestFileName));
}

}  // namespace
}  // namespace adaptrace
