# bdflat: bounded distortion parametrization in the space of metrics [CLW16].
# Layers point down only: tools -> src (bdflat::core) -> ipm -> kernels.
cmake_minimum_required(VERSION 3.25)
project(bdflat VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks only when bdflat is the top project (add_subdirectory(bdflat) from a
# parent builds the libraries and the CLI alone unless asked).
option(BDFLAT_BUILD_TESTS "Build the doctest suites" ${PROJECT_IS_TOP_LEVEL})
option(BDFLAT_BUILD_BENCH "Build the Google Benchmark suites" ${PROJECT_IS_TOP_LEVEL})
option(BDFLAT_BUILD_TOOLS "Build the bdflat command-line tool" ON)
option(BDFLAT_BUILD_PYTHON "Build the Python module (needs pybind11 and Python 3)" ON)
option(BDFLAT_INSTALL "Install rules for headers, libraries, CLI and CMake package" ON)
option(BDFLAT_BUILD_CORE "Build src/ (off: ipm + kernels only, the standalone-solver check)" ON)
option(BDFLAT_WERROR "Treat warnings as errors" OFF)
option(BDFLAT_DEVELOPER_MODE "Tests, benchmarks, tools and -Werror" OFF)
set(BDFLAT_SANITIZE "" CACHE STRING "Sanitizers, e.g. address;undefined")
option(BDFLAT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(DEFINED ENV{CI})
  set(BDFLAT_DEVELOPER_MODE ON)
endif()
if(BDFLAT_DEVELOPER_MODE)
  set(BDFLAT_BUILD_TESTS ON)
  set(BDFLAT_BUILD_BENCH ON)
endif()
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
  set(BDFLAT_BUILD_CORE OFF)
endif()
if(NOT BDFLAT_BUILD_CORE)
  set(BDFLAT_BUILD_TOOLS OFF)
  set(BDFLAT_BUILD_PYTHON OFF)
endif()
# The static libraries also go into the Python extension module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmake)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(CHOLMOD CONFIG QUIET)
if(NOT TARGET SuiteSparse::CHOLMOD)
  find_package(CHOLMOD MODULE REQUIRED)
endif()
find_package(Threads REQUIRED)  # kernels/thread_pool.cpp (our parallel loops; no OpenMP)

# Warnings as an INTERFACE target; third-party includes are SYSTEM.
add_library(bdflat_warnings INTERFACE)
target_compile_options(bdflat_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Werror=switch -Wno-unknown-pragmas)
if(BDFLAT_WERROR)
  target_compile_options(bdflat_warnings INTERFACE -Werror)
endif()
if(BDFLAT_SANITIZE)
  list(JOIN BDFLAT_SANITIZE "," _san)
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_san})
endif()
if(BDFLAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BDFLAT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback from the libraries
endif()

# Sources are compiled a few files at a time as one unit (CMake's unity build): the files of a
# target share Eigen, CHOLMOD and standard headers and their template instances, so a cold
# build (CI makes two: Release and under the sanitizers) takes less time. Names at file scope
# (anonymous namespaces) must therefore be unique within a target.
function(bdflat_unity target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
endfunction()

# Every module globs its own sources so that files can be added without
# touching the build; CONFIGURE_DEPENDS re-globs on each build.
add_subdirectory(kernels)
add_subdirectory(ipm)
if(BDFLAT_BUILD_CORE)
  add_subdirectory(src)
endif()
if(BDFLAT_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(BDFLAT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(BDFLAT_INSTALL)
  include(tools/cmake/bdflat_install.cmake)
endif()
if(BDFLAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BDFLAT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
