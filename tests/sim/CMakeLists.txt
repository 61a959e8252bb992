# One GoogleTest program per sim source, in the same sub-folder as the source it tests.
set(ARMSIM_TEST_DEFS ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
file(GLOB_RECURSE ARMSIM_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${ARMSIM_SIM_TESTS})
  get_filename_component(t ${src} NAME_WE)
  armsim_test(sim_${t} SOURCES ${src} LIBS armsim::sim)
  target_compile_definitions(sim_${t} PRIVATE ${ARMSIM_TEST_DEFS})
  target_include_directories(sim_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
