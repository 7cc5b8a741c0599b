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
  doctest_discover_tests(bdflat_tests_${module} TEST_PREFIX "${module}:"
    PROPERTIES LABELS ${module})
endfunction()

bdflat_module_tests(kernels bdflat::kernels)
bdflat_module_tests(ipm bdflat::ipm)
if(BDFLAT_BUILD_CORE)
  foreach(m mesh io metric curvature variants scp cetm layout cone_placement pipeline)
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
    doctest_discover_tests(bdflat_tests_cli TEST_PREFIX "cli:" PROPERTIES LABELS cli)
  endif()
endif()

# Repository checks that are tests too.
add_test(NAME repo:layering COMMAND ${PROJECT_SOURCE_DIR}/tools/check_layering.sh)
set_tests_properties(repo:layering PROPERTIES LABELS repo)
# clang-format 14 (.clang-format) on every tracked source; skipped without clang-format.
add_test(NAME repo:format COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check)
set_tests_properties(repo:format PROPERTIES LABELS repo SKIP_RETURN_CODE 2)
