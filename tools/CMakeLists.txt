# The `bdflat` executable: main.cpp, one cmd_<name>.cpp per subcommand and their helpers. The
# batch runner and the renderer (batch_*.cpp, render_*.cpp) are a static library of their
# own so that tests/batch can call them directly.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

file(GLOB BDFLAT_CLI_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/batch_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_*.cpp)
add_library(bdflat_cli_support STATIC ${BDFLAT_CLI_SUPPORT_SOURCES})
bdflat_unity(bdflat_cli_support)
target_include_directories(bdflat_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(bdflat_cli_support PUBLIC bdflat::core PkgConfig::CAIRO
  PRIVATE bdflat_warnings)

file(GLOB BDFLAT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(FILTER BDFLAT_CLI_SOURCES EXCLUDE REGEX "/(batch|render)_[^/]*\\.cpp$")
add_executable(bdflat ${BDFLAT_CLI_SOURCES})
target_link_libraries(bdflat PRIVATE bdflat_cli_support bdflat::core bdflat_warnings)
target_compile_definitions(bdflat PRIVATE BDFLAT_VERSION="${PROJECT_VERSION}")
