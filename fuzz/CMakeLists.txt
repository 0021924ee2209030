# Fuzz targets (docs/fuzzing.md): one harness per input reader, fuzz/<name>.cc,
# defining LLVMFuzzerTestOneInput. With RAILOPT_FUZZ (Clang) each becomes a
# libFuzzer executable; with the tests, each is also linked to replay_main.cc
# and replays its regression inputs and seed corpus as a "unit" test, so every
# normal build checks them.
set(RAILOPT_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# railopt_fuzz_target(NAME DEPS ...)
# A target whose libraries are not part of this build (RAILOPT_ONLY_DOMAINS) is
# left out.
function(railopt_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  foreach(dep ${ARG_DEPS})
    if(NOT TARGET ${dep})
      return()
    endif()
  endforeach()
  set(defines RAILOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(RAILOPT_FUZZ)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} railopt_options)
    target_compile_definitions(${name} PRIVATE ${defines})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
  if(RAILOPT_BUILD_TESTS)
    add_executable(${name}_replay ${name}.cc replay_main.cc)
    target_link_libraries(${name}_replay PRIVATE ${ARG_DEPS} railopt_options)
    target_compile_definitions(${name}_replay PRIVATE ${defines})
    add_test(NAME ${name}_replay
             COMMAND ${name}_replay ${RAILOPT_FUZZ_DIR}/regressions/${name}
                     ${RAILOPT_FUZZ_DIR}/corpus/${name}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name}_replay PROPERTIES LABELS "unit" TIMEOUT 300)
  endif()
endfunction()

railopt_fuzz_target(fuzz_study_file DEPS railopt_runner)
if(TARGET railopt_identify)
  foreach(target fuzz_study_file fuzz_study_file_replay)
    if(TARGET ${target})
      target_compile_definitions(${target} PRIVATE HAVE_RAILOPT_IDENTIFY=1)
    endif()
  endforeach()
endif()
railopt_fuzz_target(fuzz_time_history_csv DEPS railopt_signal)
railopt_fuzz_target(fuzz_measured_psd_csv DEPS railopt_signal)
railopt_fuzz_target(fuzz_track_psd_csv DEPS railopt_track)
railopt_fuzz_target(fuzz_set_value DEPS railopt_runner)
railopt_fuzz_target(fuzz_cases_where DEPS railopt_runner)
