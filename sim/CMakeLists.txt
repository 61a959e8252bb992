# armsim::sim — the harness around the tracker: one sub-folder per part (docs/architecture.md).
add_library(armsim_sim
  src/analysis/allan.cc
  src/analysis/allan_report.cc
  src/calibration/bench_calibration.cc
  src/calibration/calibration_file.cc
  src/calibration/calibration_run.cc
  src/calibration/gyro_calibration.cc
  src/calibration/mag_calibration.cc
  src/external/child_process.cc
  src/external/estimate_csv.cc
  src/external/external_tracker.cc
  src/io/atomic_file.cc
  src/io/chunked_reader.cc
  src/io/csv_format.cc
  src/io/file_names.cc
  src/io/imu_csv.cc
  src/io/output_folder.cc
  src/io/recording_checks.cc
  src/metrics/metric_catalogue.cc
  src/metrics/scoring.cc
  src/model/arm_ik.cc
  src/model/arm_model.cc
  src/model/frames.cc
  src/model/mujoco_model.cc
  src/model/sensor_step.cc
  src/motion/joint_angle_file.cc
  src/motion/motion.cc
  src/motion/motion_builder.cc
  src/motion/playback.cc
  src/run/comparison.cc
  src/run/export.cc
  src/run/regress.cc
  src/run/run.cc
  src/run/provenance.cc
  src/run/run_folder_csv.cc
  src/run/run_outputs.cc
  src/run/score_estimate.cc
  src/run/seed_study.cc
  src/run/tracker_report.cc
  src/scenario/calibration_block.cc
  src/scenario/data_paths.cc
  src/scenario/imu_block.cc
  src/scenario/motion_block.cc
  src/scenario/run_size.cc
  src/scenario/scenario.cc
  src/scenario/tracker_block.cc
  src/sensors/decimator.cc
  src/sensors/sensor_errors.cc
  src/sensors/magnetic_field.cc
  src/sensors/sensor_model.cc
  src/sensors/soft_tissue.cc
  src/sweep/slurm.cc
  src/sweep/sweep.cc
  src/sweep/sweep_results.cc
  src/sweep/sweep_runner.cc
  src/track/arm_recording.cc
  src/track/single_imu.cc)
add_library(armsim::sim ALIAS armsim_sim)
target_include_directories(armsim_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(armsim_sim PUBLIC armsim::tracker mujoco::mujoco nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)
target_compile_definitions(armsim_sim PRIVATE
  ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARMSIM_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
armsim_warnings(armsim_sim)
# the git description of the source (metrics.json, --version), refreshed at every build
set(ARMSIM_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/armsim_git.h)
add_custom_target(armsim_git_describe
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${ARMSIM_GIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitDescribe.cmake
  BYPRODUCTS ${ARMSIM_GIT_HEADER}
  COMMENT "" VERBATIM)
add_dependencies(armsim_sim armsim_git_describe)
target_include_directories(armsim_sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(armsim_sim PRIVATE ARMSIM_VERSION="${PROJECT_VERSION}")
