# libFuzzer targets for every reader (BDFLAT_FUZZ=ON, clang only). Each target runs as a
# test for a bounded time on its seed corpus (tests/fuzz/corpus/<target>/); new inputs it
# finds go to the build tree, crashes to fuzz-artifacts/ (add them to the corpus when fixed).
set(BDFLAT_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz target runs as a test")

function(bdflat_fuzz_target name)
  add_executable(bdflat_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(bdflat_fuzz_${name} PRIVATE bdflat_warnings ${ARGN})
  target_compile_options(bdflat_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(bdflat_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/fuzz-work/${name})
  set(_art ${CMAKE_CURRENT_BINARY_DIR}/fuzz-artifacts/${name}/)
  file(MAKE_DIRECTORY ${_work} ${_art})
  add_test(NAME fuzz:${name}
    COMMAND bdflat_fuzz_${name} -max_total_time=${BDFLAT_FUZZ_SECONDS} -seed=1 -timeout=10
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${_art}
      ${_work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz:${name} PROPERTIES LABELS fuzz)
endfunction()

bdflat_fuzz_target(mesh bdflat::core_io)
bdflat_fuzz_target(side_files bdflat::core_io bdflat::core_pipeline)
bdflat_fuzz_target(cbf bdflat::ipm)
