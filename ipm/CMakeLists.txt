# The SOCP solver: depends on kernels only (builds with src/ deleted).
file(GLOB BDFLAT_IPM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bdflat_ipm STATIC ${BDFLAT_IPM_SOURCES})
bdflat_unity(bdflat_ipm)
add_library(bdflat::ipm ALIAS bdflat_ipm)
target_link_libraries(bdflat_ipm PUBLIC bdflat::kernels PRIVATE bdflat_warnings)
# <bdflat/ipm.h> (include/bdflat/ipm.h) in the build tree too.
target_include_directories(bdflat_ipm PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
set_target_properties(bdflat_ipm PROPERTIES EXPORT_NAME ipm)
