file(GLOB BDFLAT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(bdflat ${BDFLAT_CLI_SOURCES})
target_link_libraries(bdflat PRIVATE bdflat::core bdflat_warnings)
target_compile_definitions(bdflat PRIVATE BDFLAT_VERSION="${PROJECT_VERSION}")
