// sim/run/regress.h: the JUnit XML report of hand-made outcomes (counts, escaping, one testcase
// per scenario), the scenario files a folder names, and a scenario that cannot run becoming an
// error outcome instead of an exception.
#include "sim/run/regress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// One of each kind: a pass, a failure with two lines, an error whose message needs escaping.
std::vector<RegressOutcome> ThreeOutcomes() {
  RegressOutcome pass;
  pass.file = "scenarios/a.yaml";
  pass.name = "a";
  pass.wall_s = 0.25;
  RegressOutcome failure;
  failure.file = "scenarios/b.yaml";
  failure.name = "b";
  failure.failures = {"wrist 0.5 > 0.3", "elbow 0.4 > 0.2"};
  failure.wall_s = 1.5;
  RegressOutcome error;
  error.file = "scenarios/c.yaml";
  error.name = "c";
  error.error = true;
  error.error_message = "c.yaml:3:1: key & <value> \"quoted\"";
  return {pass, failure, error};
}

TEST(JUnitReport, CountsTestsFailuresAndErrors) {
  const std::string x = JUnitReport(ThreeOutcomes(), 12.5);
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  EXPECT_NE(x.find("<testsuites tests=\"3\" failures=\"1\" errors=\"1\" time=\"12.500\">"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<testsuite name=\"armsim.regress\" tests=\"3\" failures=\"1\" errors=\"1\" "
                   "time=\"12.500\">"),
            std::string::npos)
      << x;
  EXPECT_EQ(Count(x, "<testcase "), 3u);
  EXPECT_EQ(Count(x, "<failure "), 1u);
  EXPECT_EQ(Count(x, "<error "), 1u);
  EXPECT_NE(x.find("</testsuites>\n"), std::string::npos);
}

TEST(JUnitReport, OneTestcasePerOutcomeWithItsTime) {
  const std::string x = JUnitReport(ThreeOutcomes(), 12.5);
  EXPECT_NE(x.find("<testcase classname=\"armsim.scenarios\" name=\"a\" "
                   "file=\"scenarios/a.yaml\" time=\"0.250\"/>"),
            std::string::npos)
      << x;  // a pass: an empty element
  EXPECT_NE(x.find("name=\"b\" file=\"scenarios/b.yaml\" time=\"1.500\">"), std::string::npos);
  EXPECT_NE(x.find("name=\"c\" file=\"scenarios/c.yaml\" time=\"0.000\">"), std::string::npos);
  // in the outcomes' order
  EXPECT_LT(x.find("name=\"a\""), x.find("name=\"b\""));
  EXPECT_LT(x.find("name=\"b\""), x.find("name=\"c\""));
}

TEST(JUnitReport, FailureHasItsFirstLineAsMessageAndEveryLineInItsBody) {
  const std::string x = JUnitReport(ThreeOutcomes(), 0.0);
  EXPECT_NE(x.find("<failure message=\"wrist 0.5 &gt; 0.3\">wrist 0.5 &gt; 0.3\n"
                   "elbow 0.4 &gt; 0.2\n</failure>"),
            std::string::npos)
      << x;
}

TEST(JUnitReport, EscapesXml) {
  const std::string x = JUnitReport(ThreeOutcomes(), 0.0);
  EXPECT_NE(x.find("<error message=\"c.yaml:3:1: key &amp; &lt;value&gt; &quot;quoted&quot;\"/>"),
            std::string::npos)
      << x;
  EXPECT_EQ(x.find("<value>"), std::string::npos);
  EXPECT_EQ(x.find("\"quoted\""), std::string::npos);
  EXPECT_EQ(x.find(" & "), std::string::npos);
  EXPECT_EQ(x.find(" > "), std::string::npos);  // the failure lines' '>' too
}

TEST(JUnitReport, AnErrorWithFailuresCountsOnceAsAnError) {
  RegressOutcome o;
  o.name = "both";
  o.error = true;
  o.error_message = "broken";
  o.failures = {"missed"};
  const std::string x = JUnitReport({o}, 0.0);
  EXPECT_NE(x.find("<testsuites tests=\"1\" failures=\"0\" errors=\"1\""), std::string::npos) << x;
  EXPECT_EQ(Count(x, "<failure "), 0u);
}

TEST(JUnitReport, NoOutcomesIsAnEmptySuite) {
  const std::string x = JUnitReport({}, 0.0);
  EXPECT_NE(x.find("<testsuites tests=\"0\" failures=\"0\" errors=\"0\" time=\"0.000\">"),
            std::string::npos)
      << x;
  EXPECT_EQ(Count(x, "<testcase "), 0u);
}

using RegressFilesTest = testing::ScratchTest;  // a scratch folder per test

TEST_F(RegressFilesTest, FolderGivesItsYamlFilesSorted) {
  const std::string b = Write("b.yaml", "name: b\n");
  const std::string a = Write("a.yaml", "name: a\n");
  Write("c.txt", "not a scenario\n");
  const std::vector<std::string> files = CollectScenarios({dir_.string()});
  EXPECT_EQ(files, (std::vector<std::string>{a, b}));
}

TEST_F(RegressFilesTest, FilesPassThroughAsGivenMissingOnesToo) {
  const std::string a = Write("a.yaml", "name: a\n");
  const std::string missing = (dir_ / "missing.yaml").string();
  const std::string text = Write("c.txt", "given by name: kept\n");
  EXPECT_EQ(CollectScenarios({missing, a, text}), (std::vector<std::string>{missing, a, text}));
  EXPECT_TRUE(CollectScenarios({}).empty());
}

TEST_F(RegressFilesTest, MissingScenarioIsAnErrorOutcome) {
  const std::string missing = (dir_ / "no_such_scenario.yaml").string();
  RegressOutcome o;
  EXPECT_NO_THROW(o = RunRegressScenario(missing, {}, ""));
  EXPECT_TRUE(o.error);
  EXPECT_FALSE(o.error_message.empty());
  EXPECT_TRUE(o.failures.empty());
  EXPECT_EQ(o.file, missing);
  EXPECT_EQ(o.name, "no_such_scenario");  // the file's stem, as no scenario gave a name
}

TEST_F(RegressFilesTest, UnreadableScenarioIsAnErrorOutcome) {
  const std::string bad = Write("bad.yaml", "name: bad\nno_such_key: 1\n");
  RegressOutcome o;
  EXPECT_NO_THROW(o = RunRegressScenario(bad, {}, (dir_ / "out").string()));
  EXPECT_TRUE(o.error);
  EXPECT_FALSE(o.error_message.empty());
  EXPECT_FALSE(fs::exists(dir_ / "out" / "bad"));  // nothing ran, nothing written
}

// Two scenarios of one name would share a run folder under -o: refused before anything runs
// (names are compared as the folders they become). A file that does not load is left to its run.
TEST_F(RegressFilesTest, DuplicateNamesShareNoRunFolder) {
  const std::string square = testing::SourcePath("scenarios/paper_square.yaml");
  const std::string bad = Write("bad.yaml", "name: bad\nno_such_key: 1\n");
  EXPECT_EQ(DuplicateRunFolders({square, bad}, {}), "");
  const std::string named =
      Write("named.yaml", std::string("name: paper_square\n") + "motion: {kind: elbow_cycles}\n");
  const std::string clash = DuplicateRunFolders({square, bad, named}, {});
  EXPECT_NE(clash.find(square + " and " + named + " are both named 'paper_square'"),
            std::string::npos)
      << clash;
  // --set name applies to every scenario: all of them clash
  EXPECT_NE(DuplicateRunFolders({square, named}, {"name=x"}), "");
}

}  // namespace
}  // namespace armsim::sim
