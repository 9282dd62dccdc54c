// A camera whose eye and target are so far apart that the view direction overflows is refused
// for that, located, rather than as "up is parallel to the view direction".

#include <adaptrace/scene/scene_file.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace adaptrace {
namespace {

TEST(SceneFileOverflow, AViewDirectionThatOverflowsIsNamed) {
  const std::string message = testing::ErrorOf([] {
    ParseSceneText(R"({"camera": {"eye": [3e38, 0, 0], "target": [-3e38, 0, 0]}})", "s.json", ".");
  });
  EXPECT_NE(message.find("s.json:1:"), std::string::npos) << message;
  EXPECT_NE(message.find("camera \"target\" - \"eye\" is [-inf, 0, 0], which is not finite"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find("parallel"), std::string::npos) << message;
}

}  // namespace
}  // namespace adaptrace
