armsim_test(tracker_rotation_test SOURCES rotation_test.cc LIBS armsim::tracker)
armsim_test(tracker_euler_kf_test SOURCES euler_kf_test.cc LIBS armsim::tracker)
armsim_test(tracker_arm_kinematics_test SOURCES arm_kinematics_test.cc LIBS armsim::tracker)
armsim_test(tracker_arm_pipeline_test SOURCES arm_pipeline_test.cc LIBS armsim::tracker)
