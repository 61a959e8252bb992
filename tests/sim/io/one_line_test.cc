#include "sim/io/one_line.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/io/errors.h"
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

TEST(OneLineTest, QuotesAtMost80BytesOfTheInput) {
  EXPECT_EQ(Quoted("abc"), "'abc'");
  const std::string q = Quoted(std::string(1000000, 'x'));
  std::string want(1, '\'');  // appended piecewise: g++ 12 warns (-Wrestrict) on a + chain
  want += std::string(80, 'x');
  want += "… (1000000 bytes in all)'";
  EXPECT_EQ(q, want);
  // a cut never splits a UTF-8 character
  std::string e;
  for (int i = 0; i < 60; ++i) e += "é";
  const std::string qe = Quoted(e);
  EXPECT_EQ(qe.substr(1, 80), e.substr(0, 80));
  EXPECT_NE(qe.find("… (120 bytes in all)"), std::string::npos) << qe;
  const std::string qo = Quoted("x" + e);  // 80 bytes end inside an é: it goes whole
  EXPECT_EQ(qo.substr(0, 1 + 79), "'x" + e.substr(0, 78));
  EXPECT_EQ(qo.substr(80, 3), "…");
}

TEST(OneLineTest, AMessageIsCappedWhateverItQuotes) {
  const std::string m = OneLine(std::string(10000000, '\n'));
  EXPECT_LT(m.size(), kMaxMessageBytes + 64);
  EXPECT_NE(m.find("(10000000 bytes in all)"), std::string::npos);
  std::string what = "f.csv:2: ";
  what += std::string(5000000, 'y');
  const InputError err(what);
  EXPECT_LT(std::string(err.what()).size(), kMaxMessageBytes + 64);
}

TEST(OneLineTest, FormatFixedStaysShortForHugeValues) {
  EXPECT_EQ(FormatFixed(23.0), "23.0");
  EXPECT_EQ(FormatFixed(1.234, 2), "1.23");
  EXPECT_EQ(FormatFixed(3e307), "3e+307");
  EXPECT_EQ(FormatFixed(-1e300), "-1e+300");
}

}  // namespace
}  // namespace armsim::sim
