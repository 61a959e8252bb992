add_subdirectory(tracker)
if(NOT ARMSIM_TRACKER_ONLY)
  add_subdirectory(sim)
  add_subdirectory(apps)
  add_subdirectory(render)
  if(ARMSIM_PYTHON)
    add_subdirectory(python)
  endif()
endif()
if(NOT ARMSIM_TRACKER_ONLY)
  # Installed-package test: install this build into a temporary prefix, then build and run the
  # stand-alone project tests/consumer against armsim::tracker from there (and check no MuJoCo).
  add_test(NAME install.consumer
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_test.sh
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${ARMSIM_SANITIZE}")
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 300 LABELS install)
endif()
