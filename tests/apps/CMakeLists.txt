# Every scenarios/*.yaml is a CTest test: `armsim run` exits 0 only when all its expectations hold.
file(GLOB ARMSIM_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(file ${ARMSIM_SCENARIOS})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME scenario.${name}
           COMMAND $<TARGET_FILE:armsim> run ${file} -o ${PROJECT_BINARY_DIR}/scenario_runs/${name} -q)
  set_tests_properties(scenario.${name} PROPERTIES TIMEOUT 300 LABELS scenario)
endforeach()

# The command line as a user meets it: help, exit codes, one-line errors, determinism, regress.
add_test(NAME apps.cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.cli PROPERTIES TIMEOUT 300 LABELS cli)

add_test(NAME apps.allan_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/allan_cli_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.allan_cli PROPERTIES TIMEOUT 120 LABELS cli)

add_test(NAME apps.calibrate_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_cli_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.calibrate_cli PROPERTIES TIMEOUT 120 LABELS cli)
# IMU-TK's real Xsens recording (docs/calibration.md): armsim calibrate against IMU-TK's own
# calibration of it, within the bootstrap σ; the full file beside the source tree (skipped where
# absent) and the committed excerpt (tests/data/imu_tk, always). Standard-library Python only.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME apps.calibrate_imu_tk
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/imu_tk_test.py
                   $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared/data/imu_tk)
  set_tests_properties(apps.calibrate_imu_tk PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                       LABELS "cli;calibration")
  add_test(NAME apps.calibrate_imu_tk_excerpt
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/imu_tk_test.py
                   $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR}
                   --csv ${PROJECT_SOURCE_DIR}/tests/data/imu_tk/xsens_every20th.csv)
  set_tests_properties(apps.calibrate_imu_tk_excerpt PROPERTIES TIMEOUT 120
                       LABELS "cli;calibration")
endif()

# armsim track (docs/track.md): help, ENU/NED, flags, every bad input, atomic output, the arm
# against a paper_square run's truth, --calibration, --reference.
add_test(NAME apps.track_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_cli_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.track_cli PROPERTIES TIMEOUT 300 LABELS cli)

# BROAD (docs/accuracy.md): total RMSE per trial and mean, BROAD's metric, with armsim track's
# defaults (the QuatFilter, interval-mean gyro samples). Regression bounds: about 1.15× each
# trial's figure when they were set, the mean 2.1° (today 1.97°).
set(ARMSIM_BROAD_MEAN 2.1)
set(ARMSIM_BROAD_TRIALS
    01_undisturbed_slow_rotation_A=2.7 02_undisturbed_slow_rotation_B=1.8
    06_undisturbed_fast_rotation_A=5.0 07_undisturbed_fast_rotation_B=2.0
    09_undisturbed_fast_rotation_with_breaks_B=1.6 10_undisturbed_slow_translation_A=2.6
    12_undisturbed_slow_translation_C=1.2 16_undisturbed_fast_translation_B=1.1
    24_disturbed_tapping_A=1.8 26_disturbed_phone_vibration_A=2.9
    28_disturbed_stationary_magnet_A=2.3 30_disturbed_stationary_magnet_C=3.4
    32_disturbed_attached_magnet_1cm=2.1 34_disturbed_attached_magnet_3cm=1.7)
set(ARMSIM_BROAD_EXCERPT 5.0)
# --offline (the forward pass's heading, the smoothed inclination): the same rule, today 1.90°.
set(ARMSIM_BROAD_OFFLINE_MEAN 1.95)
set(ARMSIM_BROAD_OFFLINE_TRIALS
    01_undisturbed_slow_rotation_A=2.6 02_undisturbed_slow_rotation_B=1.7
    06_undisturbed_fast_rotation_A=5.0 07_undisturbed_fast_rotation_B=1.95
    09_undisturbed_fast_rotation_with_breaks_B=1.55 10_undisturbed_slow_translation_A=2.6
    12_undisturbed_slow_translation_C=1.15 16_undisturbed_fast_translation_B=1.0
    24_disturbed_tapping_A=1.75 26_disturbed_phone_vibration_A=2.8
    28_disturbed_stationary_magnet_A=1.8 30_disturbed_stationary_magnet_C=3.2
    32_disturbed_attached_magnet_1cm=2.05 34_disturbed_attached_magnet_3cm=1.6)
# the 14 full trials beside the source tree (../shared/data/broad): skipped where absent
add_test(NAME apps.broad
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/broad_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR}/../shared/data/broad ${ARMSIM_BROAD_MEAN} ${ARMSIM_BROAD_TRIALS})
set_tests_properties(apps.broad PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "cli;broad")
add_test(NAME apps.broad_offline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/broad_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR}/../shared/data/broad ${ARMSIM_BROAD_OFFLINE_MEAN} --offline
                 ${ARMSIM_BROAD_OFFLINE_TRIALS})
set_tests_properties(apps.broad_offline PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     LABELS "cli;broad")
# the committed excerpt of trial 01 (tests/data/broad/README.md): always runs, default filter
# and EulerKf
add_test(NAME apps.broad_excerpt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/broad_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR}/tests/data/broad ${ARMSIM_BROAD_EXCERPT}
                 01_undisturbed_slow_rotation_A_30-46s=${ARMSIM_BROAD_EXCERPT})
set_tests_properties(apps.broad_excerpt PROPERTIES TIMEOUT 120 LABELS "cli;broad")
add_test(NAME apps.broad_excerpt_euler
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/broad_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR}/tests/data/broad 1.5 --filter euler
                 01_undisturbed_slow_rotation_A_30-46s=1.5)
set_tests_properties(apps.broad_excerpt_euler PROPERTIES TIMEOUT 120 LABELS "cli;broad")


# armsim sweep (docs/sweeps.md): -j1 = -j2, SIGKILL + --resume, shards + merge, the Slurm scripts
# run locally, failed runs, bad sweep files.
add_test(NAME apps.sweep_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.sweep_cli PROPERTIES TIMEOUT 300 LABELS cli)

# The bad-input catalogue (docs/errors.md): each input class × each kind of badness, its exit
# status and one-line message, checked against the documented table.
add_test(NAME apps.errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/errors_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.errors PROPERTIES TIMEOUT 300 LABELS cli)

# Faults (docs/errors.md): an encoder killed mid-video; a full disk (a 200 KB tmpfs; skipped where
# mounting is not allowed) under run, sweep and track. Exit 3, one line, nothing half-written.
# A 1-hour scenario within 200 MB of resident memory (docs/performance.md)
add_test(NAME apps.long_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/long_run_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR} "${ARMSIM_SANITIZE}")
set_tests_properties(apps.long_run PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "cli;long")

# Limits (docs/errors.md): run sizes checked before a run, streamed and bounded reads, files that
# are not files, short messages; peak RSS ≤ 200 MB for each (not under sanitizers).
add_test(NAME apps.limits
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/limits_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR} "${ARMSIM_SANITIZE}")
set_tests_properties(apps.limits PROPERTIES TIMEOUT 600 LABELS cli)

# The console excerpts in README.md and docs/ are what the binary prints (tools/docs-figures.sh).
add_test(NAME apps.scorecard
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scorecard_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.scorecard PROPERTIES TIMEOUT 300 LABELS cli)
add_test(NAME apps.docs_figures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_figures_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.docs_figures PROPERTIES TIMEOUT 300 LABELS cli)

# The external-tracker protocol's faults (docs/external-trackers.md): clear errors, no hang, no
# process left, the results folder's earlier run whole.
add_test(NAME apps.external_tracker
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/external_tracker_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.external_tracker PROPERTIES TIMEOUT 300 LABELS cli)

# The example external trackers through run, --compare, rerun, score, render --compare and a sweep
foreach(mode cpp python)
  add_test(NAME apps.example_tracker_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_trackers_test.sh $<TARGET_FILE:armsim>
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:armsim_example_complementary> ${mode})
  set_tests_properties(apps.example_tracker_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                       LABELS cli)
endforeach()

add_test(NAME apps.faults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh $<TARGET_FILE:armsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.faults PROPERTIES TIMEOUT 300 LABELS cli)

# Outputs stay where the user put them: hostile scenario names, duplicate names under regress -o,
# an output that is an input (track), stream inputs without -o (allan, calibrate).
add_test(NAME apps.outputs_in_place
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_in_place_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.outputs_in_place PROPERTIES TIMEOUT 300 LABELS cli)
