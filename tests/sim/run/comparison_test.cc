// DefaultComparison (sim/run/comparison.h): the rows of `armsim run --compare` on a scenario
// without a `compare:` list — the scenario's own tracker, the named variants with the setup's
// geometry, alignment and calibration, the ablations of the scenario's tracker, then
// "no calibration" where the scenario calibrates.
#include "sim/run/comparison.h"

#include <gtest/gtest.h>

#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "tracker/arm_pipeline.h"
#include "tracker/variants.h"

namespace armsim::sim {
namespace {

std::vector<std::string> NamesOf(const std::vector<ComparisonEntry>& rows) {
  std::vector<std::string> names;
  for (const ComparisonEntry& r : rows) names.push_back(r.name);
  return names;
}

const ComparisonEntry* Find(const std::vector<ComparisonEntry>& rows, const std::string& name) {
  for (const ComparisonEntry& r : rows)
    if (r.name == name) return &r;
  return nullptr;
}

// The armsim variant as a scenario would have it, with a setup of its own: lengths that are not
// the defaults, posture alignment and calibration, so that rows that lose them can be told.
TrackerConfig ArmsimSetup() {
  TrackerConfig base;
  base.variant = "armsim";
  base.params = *tracker::ArmTrackerVariant("armsim");
  base.params.geometry.upper_length_m = 0.28;
  base.params.geometry.fore_length_m = 0.26;
  base.params.alignment = tracker::AlignmentMode::kPosture;
  base.calibrate = true;
  return base;
}

TEST(DefaultComparison, DefaultTrackerClosedForm) {
  // default parameters: EulerKf, no constraints, no alignment, no warm start, no smoothing, no
  // calibration — the only ablations are the two other constraint modes (pseudo_measurement
  // needs the quaternion filter)
  const std::vector<ComparisonEntry> rows = DefaultComparison(TrackerConfig{});
  const std::vector<std::string> expected = {
      "scenario (tilt_compensated)", "paper", "tilt_compensated", "armsim", "constraints: reject",
      "constraints: project"};
  EXPECT_EQ(NamesOf(rows), expected);
}

TEST(DefaultComparison, ArmsimSetupClosedForm) {
  const std::vector<ComparisonEntry> rows = DefaultComparison(ArmsimSetup());
  const std::vector<std::string> expected = {"scenario (armsim)",
                                             "paper",
                                             "tilt_compensated",
                                             "armsim",
                                             "constraints: none",
                                             "constraints: reject",
                                             "constraints: pseudo_measurement",
                                             "no gyro-bias estimation",
                                             "no alignment",
                                             "no smoothing",
                                             "no calibration"};
  EXPECT_EQ(NamesOf(rows), expected);
}

TEST(DefaultComparison, AblationsFollowTheVariantsInTheLibrarysOrder) {
  for (const TrackerConfig& base : {TrackerConfig{}, ArmsimSetup()}) {
    const std::vector<ComparisonEntry> rows = DefaultComparison(base);
    const std::vector<tracker::NamedTracker> ablations = tracker::Ablations(base.params);
    const std::size_t first = 1 + tracker::ArmTrackerVariantNames().size();
    ASSERT_EQ(rows.size(), first + ablations.size() + (base.calibrate ? 1 : 0)) << base.variant;
    for (std::size_t i = 0; i < ablations.size(); ++i) {
      const ComparisonEntry& row = rows[first + i];
      EXPECT_EQ(row.name, ablations[i].name);
      EXPECT_EQ(row.tracker.variant, base.variant);  // an ablation of the scenario's tracker
      EXPECT_EQ(row.tracker.calibrate, base.calibrate);
      EXPECT_EQ(row.tracker.params.constraint, ablations[i].params.constraint);
      EXPECT_EQ(row.tracker.params.alignment, ablations[i].params.alignment);
      EXPECT_EQ(row.tracker.params.smoothing_s, ablations[i].params.smoothing_s);
    }
  }
}

TEST(DefaultComparison, NamesAreUnique) {
  for (const TrackerConfig& base : {TrackerConfig{}, ArmsimSetup()}) {
    const std::vector<std::string> names = NamesOf(DefaultComparison(base));
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size())
        << base.variant;
  }
}

TEST(DefaultComparison, FirstRowIsTheScenariosOwnTracker) {
  const TrackerConfig base = ArmsimSetup();
  const std::vector<ComparisonEntry> rows = DefaultComparison(base);
  ASSERT_FALSE(rows.empty());
  const TrackerConfig& t = rows.front().tracker;
  EXPECT_EQ(rows.front().name, "scenario (armsim)");
  EXPECT_EQ(t.variant, "armsim");
  EXPECT_TRUE(t.calibrate);
  EXPECT_TRUE(t.params.UsesQuatFilters());
  EXPECT_EQ(t.params.constraint, tracker::ConstraintMode::kProject);
  EXPECT_EQ(t.params.alignment, tracker::AlignmentMode::kPosture);
  EXPECT_EQ(t.params.geometry.upper_length_m, 0.28);
  EXPECT_EQ(t.params.geometry.fore_length_m, 0.26);
}

TEST(DefaultComparison, VariantRowsKeepTheSetupsGeometryAlignmentAndCalibration) {
  const TrackerConfig base = ArmsimSetup();
  const std::vector<ComparisonEntry> rows = DefaultComparison(base);
  for (const std::string& v : tracker::ArmTrackerVariantNames()) {
    const ComparisonEntry* row = Find(rows, v);
    ASSERT_NE(row, nullptr) << v;
    const TrackerConfig& t = row->tracker;
    const tracker::ArmTrackerParams preset = *tracker::ArmTrackerVariant(v);
    EXPECT_EQ(t.variant, v);
    // the setup's
    EXPECT_EQ(t.params.geometry.upper_length_m, base.params.geometry.upper_length_m) << v;
    EXPECT_EQ(t.params.geometry.fore_length_m, base.params.geometry.fore_length_m) << v;
    EXPECT_EQ(t.params.alignment, base.params.alignment) << v;
    EXPECT_EQ(t.calibrate, base.calibrate) << v;
    // the variant's own
    EXPECT_EQ(t.params.constraint, preset.constraint) << v;
    EXPECT_EQ(tracker::KindOf(t.params.upper), tracker::KindOf(preset.upper)) << v;
    EXPECT_EQ(tracker::KindOf(t.params.fore), tracker::KindOf(preset.fore)) << v;
    EXPECT_EQ(t.params.smoothing_s, preset.smoothing_s) << v;
  }
  // spot checks against the presets' documented choices (tracker/variants.h)
  EXPECT_EQ(Find(rows, "paper")->tracker.params.constraint, tracker::ConstraintMode::kReject);
  EXPECT_EQ(Find(rows, "tilt_compensated")->tracker.params.constraint,
            tracker::ConstraintMode::kNone);
  EXPECT_FALSE(Find(rows, "paper")->tracker.params.UsesQuatFilters());
  EXPECT_TRUE(Find(rows, "armsim")->tracker.params.UsesQuatFilters());
}

TEST(DefaultComparison, NoCalibrationOnlyWhereTheScenarioCalibrates) {
  TrackerConfig base;  // tilt_compensated defaults
  EXPECT_EQ(Find(DefaultComparison(base), "no calibration"), nullptr);
  base.calibrate = true;
  const std::vector<ComparisonEntry> rows = DefaultComparison(base);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().name, "no calibration");
  EXPECT_FALSE(rows.back().tracker.calibrate);
  EXPECT_EQ(rows.back().tracker.variant, base.variant);
  EXPECT_EQ(rows.back().tracker.params.constraint, base.params.constraint);
  // every other row calibrates as the scenario does
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
    EXPECT_TRUE(rows[i].tracker.calibrate) << rows[i].name;
}

}  // namespace
}  // namespace armsim::sim
