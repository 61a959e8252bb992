#include "sim/motion/joint_angle_file.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/io/errors.h"
#include "test_util.h"

namespace armsim::sim {
namespace {

class JointAngleFile : public testing::ScratchTest {
 protected:
  // the message a bad file gives (empty when it reads)
  std::string ErrorOf(const std::string& text) {
    try {
      ReadJointAngleCsv(Write("a.csv", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return {};
  }
};

TEST_F(JointAngleFile, ReadsColumnsInAnyOrderWithCommentsAndCrlf) {
  const JointAngleTrack tr = ReadJointAngleCsv(
      Write("a.csv",
            "# a comment\r\nelbow_flexion, t_s ,shoulder_flexion\r\n10,0,30\r\n\r\n20,0.01,31.5\r\n"
            "# trailing comment\n"));
  ASSERT_EQ(tr.t_s.size(), 2u);
  EXPECT_EQ(tr.t_s[1], 0.01);
  EXPECT_EQ(tr.deg[0][kElbowFlexion], 10.0);
  EXPECT_EQ(tr.deg[1][kShoulderFlexion], 31.5);
  EXPECT_TRUE(tr.has[kElbowFlexion] && tr.has[kShoulderFlexion]);
  EXPECT_FALSE(tr.has[kForearmPronation]);
  EXPECT_EQ(tr.column[kShoulderFlexion], 3u);
  EXPECT_EQ(tr.line[0], 3u);
  EXPECT_EQ(tr.line[1], 5u);
}

// every refusal is one line naming the file, the line and the column
TEST_F(JointAngleFile, BadFilesNameFileLineAndColumn) {
  const std::string p = (dir_ / "a.csv").string();
  EXPECT_EQ(ErrorOf("elbow_flexion\n1\n2\n"), p + ":1: header: no t_s column (time in seconds)");
  EXPECT_EQ(ErrorOf("t_s\n0\n1\n"), p + ":1: header: no joint column besides t_s");
  EXPECT_NE(ErrorOf("t_s,elbow\n0,1\n")
                .find(p + ":1: column 2 'elbow': not a joint of the arm "
                          "model (known: t_s, shoulder_flexion"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion,elbow_flexion\n"),
            p + ":1: column 3 'elbow_flexion': appears twice");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n0.01\n"), p + ":3: 1 fields, the header has 2");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n0.01,nan\n"),
            p + ":3: column 'elbow_flexion': not a finite number: 'nan'");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n0.01,\n"),
            p + ":3: column 'elbow_flexion': not a number: ''");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n0.02,x3\n"),
            p + ":3: column 'elbow_flexion': not a number: 'x3'");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n0.02,2\n0.02,3\n"),
            p + ":4: column 't_s': time 0.02 s does not increase (previous 0.02 s)");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n"), p + ": 1 samples: a trajectory needs at least 2");
  EXPECT_EQ(ErrorOf("# nothing\n"), p + ": empty joint-angle file (no header)");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n" + std::string(5000, '1')),
            p + ":3: line longer than 4096 bytes: not a joint-angle CSV");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n1,2\n"), "");
  EXPECT_EQ(ErrorOf("t_s,elbow_flexion\n0,1\n1,2"), "");  // no line end at the end
  EXPECT_THROW(ReadJointAngleCsv((dir_ / "missing.csv").string()), InputError);
}

// the window a scenario plays: samples with start_s ≤ t ≤ end_s (end_s < 0: to the last)
TEST_F(JointAngleFile, WindowHoldsTheSamplesBetweenItsEnds) {
  const JointAngleTrack tr =
      ReadJointAngleCsv(Write("a.csv", "t_s,elbow_flexion\n0,1\n1,2\n2,3\n3,4\n"));
  EXPECT_EQ(JointAngleWindow(tr, 0.0, -1.0), (std::pair<std::size_t, std::size_t>{0, 3}));
  EXPECT_EQ(JointAngleWindow(tr, 0.5, 2.5), (std::pair<std::size_t, std::size_t>{1, 2}));
  EXPECT_THROW(JointAngleWindow(tr, 2.5, -1.0), InputError);  // one sample
  EXPECT_THROW(JointAngleWindow(tr, 9.0, -1.0), InputError);  // none
}

}  // namespace
}  // namespace armsim::sim
