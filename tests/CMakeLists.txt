# One doctest executable per module folder tests/<module>/ (files *_test.cpp).
# ipm and kernels tests link only their libraries (the standalone check).
find_package(doctest REQUIRED)
include(${doctest_DIR}/doctest.cmake)
add_library(bdflat_test_main STATIC support/doctest_main.cpp)
target_link_libraries(bdflat_test_main PUBLIC doctest::doctest)
target_compile_definitions(bdflat_test_main PUBLIC
  BDFLAT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  BDFLAT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  BDFLAT_SHARED_TOOLS_DIR="${PROJECT_SOURCE_DIR}/../shared/tools")

function(bdflat_module_tests module)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(bdflat_tests_${module} ${_srcs})
  target_include_directories(bdflat_tests_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bdflat_tests_${module} PRIVATE bdflat_test_main bdflat_warnings ${ARGN})
  bdflat_unity(bdflat_tests_${module})
  doctest_discover_tests(bdflat_tests_${module} TEST_PREFIX "${module}:"
    PROPERTIES LABELS ${module})
endfunction()

bdflat_module_tests(kernels bdflat::kernels)
bdflat_module_tests(ipm bdflat::ipm)
if(BDFLAT_BUILD_CORE)
  foreach(m mesh io metric curvature variants scp cetm flatten layout cone_placement pipeline api)
    bdflat_module_tests(${m} bdflat::core_${m})
  endforeach()
  if(TARGET bdflat_tests_layout)  # the layout tests read shared meshes (eight.obj)
    target_link_libraries(bdflat_tests_layout PRIVATE bdflat::core_io)
  endif()
endif()
if(BDFLAT_BUILD_TOOLS)
  # CLI tests run the real executable.
  file(GLOB _cli CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
  if(_cli)
    add_executable(bdflat_tests_cli ${_cli})
    target_include_directories(bdflat_tests_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(bdflat_tests_cli PRIVATE bdflat_test_main bdflat_warnings)
    target_compile_definitions(bdflat_tests_cli PRIVATE BDFLAT_EXE="$<TARGET_FILE:bdflat>")
    add_dependencies(bdflat_tests_cli bdflat)
    bdflat_unity(bdflat_tests_cli)
    doctest_discover_tests(bdflat_tests_cli TEST_PREFIX "cli:" PROPERTIES LABELS cli)
  endif()
endif()

if(BDFLAT_FUZZ AND BDFLAT_BUILD_CORE)
  add_subdirectory(fuzz)
endif()

# Repository checks that are tests too.
add_test(NAME repo:layering COMMAND ${PROJECT_SOURCE_DIR}/tools/check_layering.sh)
set_tests_properties(repo:layering PROPERTIES LABELS repo)
# clang-format 14 (.clang-format) on every tracked source; skipped without clang-format.
add_test(NAME repo:format COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check)
set_tests_properties(repo:format PROPERTIES LABELS repo SKIP_RETURN_CODE 2)

# The installed package seen from outside: cmake --install into a temporary prefix, a
# consumer project built against it (find_package + pkg-config), the README's C++ example,
# add_subdirectory(bdflat) (tests/consumer/run.sh).
if(BDFLAT_BUILD_TOOLS)
  add_test(NAME consumer:install
    COMMAND ${PROJECT_SOURCE_DIR}/tests/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(consumer:install PROPERTIES LABELS consumer TIMEOUT 600)
endif()
# The Python module (python/tests, pytest from Debian's interpreter) with the built package.
if(TARGET bdflat_python)
  add_test(NAME python:pytest
    COMMAND ${BDFLAT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python:pytest PROPERTIES LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${BDFLAT_PYTHON_DIR};BDFLAT_EXE=$<TARGET_FILE:bdflat>;BDFLAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
# The README's shell examples, run as written (tests/readme_examples_test.sh).
if(BDFLAT_BUILD_TOOLS)
  add_test(NAME repo:readme_examples
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples_test.sh $<TARGET_FILE:bdflat>
            ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(repo:readme_examples PROPERTIES LABELS repo)
endif()
# Batch runs and pictures (tools/cli/batch_*, render_*): unit tests of the support library,
# and the fan-out engines for real: a one-node Slurm cluster on localhost and GNU parallel.
if(BDFLAT_BUILD_TOOLS)
  file(GLOB _batch CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/batch/*_test.cpp)
  add_executable(bdflat_tests_batch ${_batch})
  target_include_directories(bdflat_tests_batch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bdflat_tests_batch PRIVATE bdflat_test_main bdflat_cli_support
    bdflat_warnings)
  target_compile_definitions(bdflat_tests_batch PRIVATE BDFLAT_EXE="$<TARGET_FILE:bdflat>")
  add_dependencies(bdflat_tests_batch bdflat)
  doctest_discover_tests(bdflat_tests_batch TEST_PREFIX "batch:" PROPERTIES LABELS batch)
  add_test(NAME batch:slurm_cluster
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch/slurm_cluster_test.sh $<TARGET_FILE:bdflat>)
  add_test(NAME batch:gnu_parallel
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch/gnu_parallel_test.sh $<TARGET_FILE:bdflat>)
  set_tests_properties(batch:slurm_cluster batch:gnu_parallel PROPERTIES LABELS batch TIMEOUT 300)
endif()
