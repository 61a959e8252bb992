add_library(armsim_sim
  src/allan.cc
  src/arm_ik.cc
  src/arm_model.cc
  src/atomic_file.cc
  src/bench_calibration.cc
  src/calibration_run.cc
  src/decimator.cc
  src/frames.cc
  src/motion.cc
  src/motion_builder.cc
  src/mujoco_model.cc
  src/playback.cc
  src/run.cc
  src/scenario.cc
  src/scoring.cc
  src/sensor_errors.cc
  src/sensor_model.cc
  src/soft_tissue.cc
  src/sweep.cc
  src/sweep_results.cc
  src/tracker_report.cc)
add_library(armsim::sim ALIAS armsim_sim)
target_include_directories(armsim_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(armsim_sim PUBLIC armsim::tracker mujoco::mujoco nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)
target_compile_definitions(armsim_sim PRIVATE
  ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARMSIM_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
armsim_warnings(armsim_sim)
