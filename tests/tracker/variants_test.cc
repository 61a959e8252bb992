// The named arm trackers (tracker/variants.h): the names and their list, each variant's filter,
// heading, constraint and smoothing choices, that every variant and ablation validates, and the
// ablations' names, order and the one field each takes back.
#include "tracker/variants.h"

#include <gtest/gtest.h>

#include <optional>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "tracker/arm_pipeline.h"
#include "tracker/param_error.h"

namespace armsim::tracker {
namespace {

// The choices of an ArmTrackerParams that the variants and ablations set (every other field
// stays at its default), comparable as a whole.
struct Choices {
  FilterKind upper = FilterKind::kEulerKf, fore = FilterKind::kEulerKf;
  bool upper_bias = false, fore_bias = false;  // quat filter: estimate_gyro_bias
  ConstraintMode constraint = ConstraintMode::kNone;
  AlignmentMode alignment = AlignmentMode::kNone;
  double warm_start_s = 0.0, smoothing_s = 0.0;
  bool operator==(const Choices&) const = default;
};

std::ostream& operator<<(std::ostream& out, const Choices& c) {
  return out << "{upper " << ToString(c.upper) << (c.upper_bias ? "+bias" : "") << ", fore "
             << ToString(c.fore) << (c.fore_bias ? "+bias" : "") << ", constraint "
             << ToString(c.constraint) << ", alignment " << ToString(c.alignment)
             << ", warm_start_s " << c.warm_start_s << ", smoothing_s " << c.smoothing_s << "}";
}

bool EstimatesBias(const SegmentFilterParams& s) {
  const auto* q = std::get_if<QuatFilterParams>(&s);
  return q != nullptr && q->estimate_gyro_bias;
}

Choices ChoicesOf(const ArmTrackerParams& p) {
  Choices c;
  c.upper = KindOf(p.upper);
  c.fore = KindOf(p.fore);
  c.upper_bias = EstimatesBias(p.upper);
  c.fore_bias = EstimatesBias(p.fore);
  c.constraint = p.constraint;
  c.alignment = p.alignment;
  c.warm_start_s = p.warm_start_s;
  c.smoothing_s = p.smoothing_s;
  return c;
}

ArmTrackerParams Variant(const char* name) {
  const std::optional<ArmTrackerParams> p = ArmTrackerVariant(name);
  EXPECT_TRUE(p.has_value()) << name;
  return p.value_or(ArmTrackerParams{});
}

std::vector<std::string> NamesOf(const std::vector<NamedTracker>& trackers) {
  std::vector<std::string> out;
  for (const NamedTracker& t : trackers) out.push_back(t.name);
  return out;
}

// ---- names ----

TEST(ArmTrackerVariantsTest, NamesInOrder) {
  EXPECT_EQ(ArmTrackerVariantNames(),
            (std::vector<std::string>{"paper", "tilt_compensated", "armsim"}));
}

TEST(ArmTrackerVariantsTest, ListJoinsTheNames) {
  EXPECT_EQ(ArmTrackerVariantList(), "paper, tilt_compensated, armsim");
}

TEST(ArmTrackerVariantsTest, EveryListedNameIsKnown) {
  for (const std::string& name : ArmTrackerVariantNames())
    EXPECT_TRUE(ArmTrackerVariant(name).has_value()) << name;
}

TEST(ArmTrackerVariantsTest, UnknownNameIsNullopt) {
  EXPECT_FALSE(ArmTrackerVariant("").has_value());
  EXPECT_FALSE(ArmTrackerVariant("Paper").has_value());  // names are case-sensitive
  EXPECT_FALSE(ArmTrackerVariant("quat").has_value());
  EXPECT_FALSE(ArmTrackerVariant("armsim ").has_value());
}

// ---- the variants ----

TEST(ArmTrackerVariantsTest, PaperIsEulerKfWithThePapersHeadingAndReject) {
  const ArmTrackerParams p = Variant("paper");
  ASSERT_TRUE(std::holds_alternative<EulerKfParams>(p.upper));
  ASSERT_TRUE(std::holds_alternative<EulerKfParams>(p.fore));
  EXPECT_EQ(std::get<EulerKfParams>(p.upper).heading, HeadingMode::kPaper);
  EXPECT_EQ(std::get<EulerKfParams>(p.fore).heading, HeadingMode::kPaper);
  EXPECT_EQ(p.constraint, ConstraintMode::kReject);
  EXPECT_FALSE(p.UsesQuatFilters());
  EXPECT_EQ(p.alignment, AlignmentMode::kNone);
  EXPECT_EQ(p.warm_start_s, 0.0);
  EXPECT_EQ(p.smoothing_s, 0.0);
  // every other EulerKf field at its default
  const EulerKfParams d;
  EXPECT_EQ(std::get<EulerKfParams>(p.upper).integration, d.integration);
  EXPECT_EQ(std::get<EulerKfParams>(p.upper).tilt_noise_rad, d.tilt_noise_rad);
}

TEST(ArmTrackerVariantsTest, TiltCompensatedIsEulerKfWithALevelledHeadingAndNoConstraints) {
  const ArmTrackerParams p = Variant("tilt_compensated");
  ASSERT_TRUE(std::holds_alternative<EulerKfParams>(p.upper));
  ASSERT_TRUE(std::holds_alternative<EulerKfParams>(p.fore));
  EXPECT_EQ(std::get<EulerKfParams>(p.upper).heading, HeadingMode::kTiltCompensated);
  EXPECT_EQ(std::get<EulerKfParams>(p.fore).heading, HeadingMode::kTiltCompensated);
  EXPECT_EQ(p.constraint, ConstraintMode::kNone);
  EXPECT_FALSE(p.UsesQuatFilters());
  EXPECT_EQ(p.smoothing_s, 0.0);
}

TEST(ArmTrackerVariantsTest, ArmsimIsQuatFilterWithShortLowPassProjectAndSmoothing) {
  const ArmTrackerParams p = Variant("armsim");
  ASSERT_TRUE(std::holds_alternative<QuatFilterParams>(p.upper));
  ASSERT_TRUE(std::holds_alternative<QuatFilterParams>(p.fore));
  EXPECT_TRUE(p.UsesQuatFilters());
  for (const SegmentFilterParams* s : {&p.upper, &p.fore}) {
    const QuatFilterParams& q = std::get<QuatFilterParams>(*s);
    EXPECT_EQ(q.acc_lp_tau_s, 0.1);  // the constant as written
    EXPECT_TRUE(q.estimate_gyro_bias);
    EXPECT_EQ(q.gyro_noise_radps, QuatFilterParams{}.gyro_noise_radps);  // the rest: defaults
  }
  EXPECT_EQ(p.constraint, ConstraintMode::kProject);
  EXPECT_EQ(p.smoothing_s, 0.15);
  EXPECT_EQ(p.warm_start_s, 0.0);
  EXPECT_EQ(p.alignment, AlignmentMode::kNone);
}

TEST(ArmTrackerVariantsTest, EveryVariantValidates) {
  for (const std::string& name : ArmTrackerVariantNames()) {
    const ArmTrackerParams p = Variant(name.c_str());
    EXPECT_NO_THROW(p.Validate()) << name;
  }
}

TEST(ArmTrackerVariantsTest, AVariantWithABadFieldNamesItFromTheOutermostStruct) {
  ArmTrackerParams p = Variant("armsim");
  std::get<QuatFilterParams>(p.fore).acc_lp_tau_s = -1.0;
  try {
    p.Validate();
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.params(), "ArmTrackerParams");
    EXPECT_EQ(e.field(), "fore.acc_lp_tau_s");
    EXPECT_EQ(e.leaf(), "acc_lp_tau_s");
  }
}

// ---- ablations ----

TEST(AblationsTest, ArmsimNamesInOrder) {
  EXPECT_EQ(NamesOf(Ablations(Variant("armsim"))),
            (std::vector<std::string>{"constraints: none", "constraints: reject",
                                      "constraints: pseudo_measurement", "no gyro-bias estimation",
                                      "no smoothing"}));
}

TEST(AblationsTest, ArmsimEachDiffersInExactlyTheStatedField) {
  const ArmTrackerParams base = Variant("armsim");
  const std::vector<NamedTracker> ab = Ablations(base);
  ASSERT_EQ(ab.size(), 5u);
  const Choices b = ChoicesOf(base);

  Choices none = b;
  none.constraint = ConstraintMode::kNone;
  EXPECT_EQ(ChoicesOf(ab[0].params), none) << ab[0].name;

  Choices reject = b;
  reject.constraint = ConstraintMode::kReject;
  EXPECT_EQ(ChoicesOf(ab[1].params), reject) << ab[1].name;

  Choices pseudo = b;
  pseudo.constraint = ConstraintMode::kPseudoMeasurement;
  EXPECT_EQ(ChoicesOf(ab[2].params), pseudo) << ab[2].name;

  Choices no_bias = b;
  no_bias.upper_bias = no_bias.fore_bias = false;
  EXPECT_EQ(ChoicesOf(ab[3].params), no_bias) << ab[3].name;
  // the filters stay the armsim ones otherwise (the short low-pass is kept)
  EXPECT_EQ(std::get<QuatFilterParams>(ab[3].params.upper).acc_lp_tau_s,
            std::get<QuatFilterParams>(base.upper).acc_lp_tau_s);

  Choices no_smoothing = b;
  no_smoothing.smoothing_s = 0.0;
  EXPECT_EQ(ChoicesOf(ab[4].params), no_smoothing) << ab[4].name;
}

TEST(AblationsTest, PaperHasNoPseudoMeasurementAndNoGyroBiasEntry) {
  const ArmTrackerParams base = Variant("paper");
  const std::vector<NamedTracker> ab = Ablations(base);
  EXPECT_EQ(NamesOf(ab), (std::vector<std::string>{"constraints: none", "constraints: project"}));
  ASSERT_EQ(ab.size(), 2u);
  Choices none = ChoicesOf(base), project = ChoicesOf(base);
  none.constraint = ConstraintMode::kNone;
  project.constraint = ConstraintMode::kProject;
  EXPECT_EQ(ChoicesOf(ab[0].params), none);
  EXPECT_EQ(ChoicesOf(ab[1].params), project);
  // the heading choice travels with the ablation
  EXPECT_EQ(std::get<EulerKfParams>(ab[1].params.fore).heading, HeadingMode::kPaper);
}

TEST(AblationsTest, TiltCompensatedTakesBackOnlyItsConstraint) {
  EXPECT_EQ(NamesOf(Ablations(Variant("tilt_compensated"))),
            (std::vector<std::string>{"constraints: reject", "constraints: project"}));
}

TEST(AblationsTest, AlignmentAndWarmStartAreTakenBackWhereUsed) {
  ArmTrackerParams base = Variant("armsim");
  base.alignment = AlignmentMode::kPosture;
  base.warm_start_s = 2.0;
  const std::vector<NamedTracker> ab = Ablations(base);
  ASSERT_EQ(NamesOf(ab),
            (std::vector<std::string>{"constraints: none", "constraints: reject",
                                      "constraints: pseudo_measurement", "no gyro-bias estimation",
                                      "no alignment", "no warm start", "no smoothing"}));
  Choices no_alignment = ChoicesOf(base), no_warm = ChoicesOf(base);
  no_alignment.alignment = AlignmentMode::kNone;
  no_warm.warm_start_s = 0.0;
  EXPECT_EQ(ChoicesOf(ab[4].params), no_alignment);
  EXPECT_EQ(ChoicesOf(ab[5].params), no_warm);
}

TEST(AblationsTest, EveryAblationOfEveryVariantValidates) {
  for (const std::string& name : ArmTrackerVariantNames()) {
    for (const NamedTracker& t : Ablations(Variant(name.c_str())))
      EXPECT_NO_THROW(t.params.Validate()) << name << " / " << t.name;
  }
}

}  // namespace
}  // namespace armsim::tracker
