# Fuzz targets (docs/fuzzing.md). Each target's harness (fuzz_<name>.cc) builds twice:
# - always, with replay_main.cc, as fuzz_<name>_replay: CTest (fuzz.replay.<name>) feeds it the
#   committed regression inputs (regressions/<name>/) and the seed files, so that a fixed finding
#   stays fixed in the normal build;
# - with -DARMSIM_FUZZ=ON and clang, as the libFuzzer program fuzz_<name> (every library is then
#   instrumented for coverage: -fsanitize=fuzzer-no-link, top-level CMakeLists.txt). `make fuzz`
#   configures that build, runs each target and reports findings (tools/fuzz.sh).
set(ARMSIM_FUZZ_TARGETS scenario sweep imu_csv chunked_reader)
foreach(name ${ARMSIM_FUZZ_TARGETS})
  set(variants ${name}_replay)
  if(ARMSIM_FUZZ)
    list(APPEND variants ${name})
  endif()
  foreach(variant ${variants})
    set(target fuzz_${variant})
    add_executable(${target} fuzz_${name}.cc)
    if(variant STREQUAL name)
      target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    else()
      target_sources(${target} PRIVATE replay_main.cc)
    endif()
    target_link_libraries(${target} PRIVATE armsim::sim)
    target_compile_definitions(${target} PRIVATE ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    armsim_warnings(${target})
  endforeach()
endforeach()

if(ARMSIM_BUILD_TESTS)
  set(seeds_scenario ${PROJECT_SOURCE_DIR}/scenarios)
  set(seeds_sweep ${PROJECT_SOURCE_DIR}/scenarios/sweeps)
  set(seeds_imu_csv ${PROJECT_SOURCE_DIR}/tests/data/broad)
  set(seeds_chunked_reader ${PROJECT_SOURCE_DIR}/fuzz/regressions/chunked_reader)
  foreach(name ${ARMSIM_FUZZ_TARGETS})
    add_test(NAME fuzz.replay.${name}
             COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                     ${seeds_${name}})
    set_tests_properties(fuzz.replay.${name} PROPERTIES TIMEOUT 300 LABELS fuzz)
  endforeach()
endif()
