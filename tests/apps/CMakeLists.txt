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
