#include "sim/io/one_line.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/scenario/scenario.h"

namespace armsim::sim {
namespace {

TEST(OneLineTest, WritesOutControlCharactersAndKeepsTheRest) {
  EXPECT_EQ(OneLine("plain text: 1.5 µT"), "plain text: 1.5 µT");
  EXPECT_EQ(OneLine("a\nb\rc\td"), "a\\nb\\rc\\td");
  EXPECT_EQ(OneLine(std::string("nul\0here", 8)), "nul\\x00here");
  EXPECT_EQ(OneLine("\x1e\x7f"), "\\x1e\\x7f");
  EXPECT_EQ(OneLine(""), "");
}

// Found by fuzz_scenario: yaml-cpp quotes the character after a bad backslash escape raw, so a
// backslash before a line break made a two-line message.
TEST(OneLineTest, ScenarioErrorsStayOneLine) {
  const ScenarioError e("scenario.yaml:3:9: YAML syntax error: unknown escape character: \n");
  EXPECT_EQ(std::string(e.what()),
            "scenario.yaml:3:9: YAML syntax error: unknown escape character: \\n");
}

}  // namespace
}  // namespace armsim::sim
