add_library(armsim_tracker
  src/rotation.cc
  src/euler_kf.cc
  src/quat_filter.cc
  src/mag_delay.cc
  src/quat_smoother.cc
  src/arm_kinematics.cc
  src/elbow_constraints.cc
  src/arm_pipeline.cc
  src/orientation_smoother.cc
  src/accel_calibration.cc
  src/calib_lm.cc
  src/calib_acor.cc
  src/calib_aco_paper.cc
  src/static_detector.cc
  src/mounting_alignment.cc
  src/triad_alignment.cc
  src/sample_health.cc
  src/param_error.cc
  src/variants.cc)
add_library(armsim::tracker ALIAS armsim_tracker)
set_target_properties(armsim_tracker PROPERTIES EXPORT_NAME tracker OUTPUT_NAME armsim_tracker
                      POSITION_INDEPENDENT_CODE ON)
# Sources include "tracker/foo.h"; installed headers live under include/armsim/tracker/.
target_include_directories(armsim_tracker PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/armsim>)
target_link_libraries(armsim_tracker PUBLIC Eigen3::Eigen)
target_compile_features(armsim_tracker PUBLIC cxx_std_20)
armsim_warnings(armsim_tracker)
