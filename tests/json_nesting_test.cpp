// Nesting deep enough to exhaust the stack ([[[... or {"a":{"a":... a million levels) is
// refused at the first level beyond kMaxJsonNesting, with its location.

#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/located_json.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::ErrorOf;
using testing::kTestFileName;
using testing::SceneError;

std::string Repeat(std::string_view text, size_t times) {
  std::string out;
  out.reserve(text.size() * times);
  for (size_t i = 0; i < times; ++i) out += text;
  return out;
}

constexpr size_t kMillion = 1000000;

TEST(JsonNesting, AMillionOpenArraysStopAtTheLimit) {
  const std::string text = Repeat("[", kMillion);
  EXPECT_EQ(ErrorOf([&] { ParseLocatedJson(text, "deep.json"); }),
            fmt::format("deep.json:1:{}: error: arrays and objects nested deeper than {} levels",
                        kMaxJsonNesting + 1, kMaxJsonNesting));
}

TEST(JsonNesting, AMillionNestedObjectsStopAtTheLimit) {
  // {"a":{"a":... with each level 5 characters wide; closed, too, so the text is valid JSON.
  const std::string text = Repeat("{\"a\":", kMillion) + "0" + Repeat("}", kMillion);
  EXPECT_EQ(ErrorOf([&] { ParseLocatedJson(text, "deep.json"); }),
            fmt::format("deep.json:1:{}: error: arrays and objects nested deeper than {} levels",
                        5 * kMaxJsonNesting + 1, kMaxJsonNesting));
}

TEST(JsonNesting, TheLimitItselfIsAccepted) {
  const size_t depth = size_t(kMaxJsonNesting);
  const LocatedJson document =
      ParseLocatedJson(Repeat("[", depth) + Repeat("]", depth), "limit.json");
  const LocatedValue* value = &document.root();
  size_t levels = 0;
  while (value->is_array() && !value->elements().empty()) {
    value = &value->elements()[0];
    ++levels;
  }
  EXPECT_EQ(levels + 1, depth);
  EXPECT_NE(
      ErrorOf([&] { ParseLocatedJson(Repeat("[", depth + 1), "over.json"); }).find("nested deeper"),
      std::string::npos);
}

TEST(JsonNesting, DeepNestingInsideAScenePointsAtTheLevelTooMany) {
  // Objects, then arrays: the document's own two levels count too.
  const std::string text = "{\"objects\": " + Repeat("[", kMillion);
  EXPECT_EQ(SceneError(text),
            fmt::format("{}:1:{}: error: arrays and objects nested deeper than {} levels",
                        kTestFileName, 13 + kMaxJsonNesting - 1, kMaxJsonNesting));
}

}  // namespace
}  // namespace adaptrace
