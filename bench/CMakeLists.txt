# bench/<module>_bench.cpp -> bdflat_bench_<module>.
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${_benches})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_bench" "" module ${name})
  if(NOT BDFLAT_BUILD_CORE AND NOT module MATCHES "^(kernels|ipm)$")
    continue()
  endif()
  add_executable(bdflat_bench_${module} ${src})
  target_include_directories(bdflat_bench_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(_libs bdflat::ipm)
  if(BDFLAT_BUILD_CORE)
    list(APPEND _libs bdflat::core)
  endif()
  target_link_libraries(bdflat_bench_${module} PRIVATE ${_libs} benchmark::benchmark
    bdflat_warnings)
  target_compile_definitions(bdflat_bench_${module} PRIVATE
    BDFLAT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endforeach()

# The CLI's param through the public C++ API, timed (compares a library caller with the CLI).
if(BDFLAT_BUILD_CORE)
  add_executable(bdflat_param_api param_api_main.cpp)
  target_link_libraries(bdflat_param_api PRIVATE bdflat::bdflat bdflat_warnings)
endif()
