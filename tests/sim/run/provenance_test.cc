#include "sim/run/provenance.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/io/errors.h"
#include "sim/run/run.h"
#include "test_util.h"

namespace armsim::sim {
namespace {

TEST(Provenance, ARunRecordsItsScenarioAndReadsItBackAsRun) {
  const std::vector<std::string> overrides = {"motion.laps=1", "imu.fore.rate_hz=50",
                                              "expect[0].max=0.25"};
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"), overrides);
  const RunResult run = RunScenario(sc);
  const Json& m = run.metrics;
  EXPECT_EQ(m["scenario_dir"], testing::SourcePath("scenarios"));
  EXPECT_EQ(m["scenario_overrides"].get<std::vector<std::string>>(), overrides);
  EXPECT_EQ(m["armsim"]["version"], ArmsimVersion());
  EXPECT_NE(m["scenario_yaml"].get<std::string>().find("rate_hz: 50"), std::string::npos);
  // read back: the same scenario, the expectations' locations in the original file included
  const Scenario back = RecordedScenario(m, "metrics.json");
  EXPECT_EQ(back.fore.rate_hz, 50.0);
  EXPECT_EQ(back.model, sc.model);
  ASSERT_EQ(back.expect.size(), sc.expect.size());
  for (std::size_t k = 0; k < sc.expect.size(); ++k)
    EXPECT_EQ(back.expect[k].where, sc.expect[k].where);
  EXPECT_EQ(*back.expect[0].max, 0.25);
  // and its resolved YAML, read on its own, is that scenario too
  const Scenario flat = LoadScenarioText("flat.yaml", m["scenario_yaml"].get<std::string>(), {},
                                         m["scenario_dir"].get<std::string>());
  EXPECT_EQ(flat.fore.rate_hz, 50.0);
  EXPECT_EQ(flat.motion_kind, sc.motion_kind);
}

TEST(Provenance, AFolderWithoutTheKeysIsRefused) {
  Json m = {{"scenario", "x"}};
  try {
    RecordedScenario(m, "old/metrics.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("old/metrics.json: no scenario_source", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace armsim::sim
