#include "objscan/capture/ui_script.h"

#include "capture_testing.h"
#include "objscan/core/error.h"

namespace objscan::capture {
namespace {

TEST(UiScript, StepsAreReadInOrderWithTheirArguments) {
  const auto steps =
      parse_ui_script("# a test\n30 space\n\n60 screenshot shot 1.png  \n90 wait # hold\n120 quit\n", "s");
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].frame, 30);
  EXPECT_EQ(steps[0].command, "space");
  EXPECT_EQ(steps[1].argument, "shot 1.png");
  EXPECT_EQ(steps[2].command, "wait");
  EXPECT_EQ(steps[3].command, "quit");
}

TEST(UiScript, BadLinesAreErrorsNamingTheLine) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_ui_script(text, "script.txt");
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of("10 space\n20 jump\n"), ::testing::HasSubstr("script.txt:2: unknown command \"jump\""));
  EXPECT_THAT(error_of("x space\n"), ::testing::HasSubstr("script.txt:1"));
  EXPECT_THAT(error_of("10 screenshot\n"), ::testing::HasSubstr("needs an argument"));
  EXPECT_THAT(error_of("10 space now\n"), ::testing::HasSubstr("takes no argument"));
  EXPECT_THAT(error_of("20 space\n10 tab\n"), ::testing::HasSubstr("before the previous"));
}

}  // namespace
}  // namespace objscan::capture
