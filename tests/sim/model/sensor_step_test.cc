#include "sim/model/sensor_step.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>

#include "sim/model/mujoco_model.h"
#include "test_util.h"

namespace armsim::sim {
namespace {

bool SameBits(const mjtNum* a, const mjtNum* b, int n) {
  return std::memcmp(a, b, sizeof(mjtNum) * static_cast<std::size_t>(n)) == 0;
}

TEST(SensorStep, TheArmModelUsesTheKinematicStages) {
  const ModelPtr m = testing::ArmModelForTest();
  EXPECT_EQ(PipelineFor(m.get()), SensorPipeline::kKinematic);
}

TEST(SensorStep, KinematicStagesGiveTheSameBitsAsMjInverse) {
  // random joint states over the model's range (shoulder to wrist, fast motion): what the
  // harness reads after a step is bit-identical between the two pipelines
  const ModelPtr m = testing::ArmModelForTest();
  DataPtr lean = MakeData(m.get()), full = MakeData(m.get());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), rate(-8.0, 8.0), acc(-200.0, 200.0);
  for (int trial = 0; trial < 200; ++trial) {
    for (int j = 0; j < m->nv; ++j) {
      lean->qpos[j] = full->qpos[j] = angle(rng);
      lean->qvel[j] = full->qvel[j] = rate(rng);
      lean->qacc[j] = full->qacc[j] = acc(rng);
    }
    SensorStep(m.get(), lean.get(), SensorPipeline::kKinematic);
    SensorStep(m.get(), full.get(), SensorPipeline::kInverse);
    ASSERT_TRUE(SameBits(lean->sensordata, full->sensordata, m->nsensordata)) << trial;
    ASSERT_TRUE(SameBits(lean->site_xpos, full->site_xpos, 3 * m->nsite)) << trial;
    ASSERT_TRUE(SameBits(lean->site_xmat, full->site_xmat, 9 * m->nsite)) << trial;
    ASSERT_TRUE(SameBits(lean->cvel, full->cvel, 6 * m->nbody)) << trial;
    ASSERT_TRUE(SameBits(lean->cacc, full->cacc, 6 * m->nbody)) << trial;
    for (int site = 0; site < m->nsite; ++site) {  // what soft tissue reads
      mjtNum va[6], vb[6], aa[6], ab[6];
      mj_objectVelocity(m.get(), lean.get(), mjOBJ_SITE, site, va, 1);
      mj_objectVelocity(m.get(), full.get(), mjOBJ_SITE, site, vb, 1);
      mj_objectAcceleration(m.get(), lean.get(), mjOBJ_SITE, site, aa, 1);
      mj_objectAcceleration(m.get(), full.get(), mjOBJ_SITE, site, ab, 1);
      ASSERT_TRUE(SameBits(va, vb, 6) && SameBits(aa, ab, 6)) << trial << " site " << site;
    }
  }
}

TEST(SensorStep, ASensorTheStagesDoNotComputeFallsBackToMjInverse) {
  const std::string xml =
      "<mujoco><worldbody><body><joint type='hinge'/><geom size='0.1'/>"
      "<site name='s'/></body></worldbody><sensor><touch site='s'/></sensor></mujoco>";
  char err[256] = "";
  const auto vfs = std::make_unique<mjVFS>();  // large: not on the stack
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "touch.xml", static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  ModelPtr m(mj_loadXML("touch.xml", vfs.get(), err, sizeof(err)));
  mj_deleteVFS(vfs.get());
  ASSERT_NE(m, nullptr) << err;
  EXPECT_EQ(PipelineFor(m.get()), SensorPipeline::kInverse);
}

}  // namespace
}  // namespace armsim::sim
