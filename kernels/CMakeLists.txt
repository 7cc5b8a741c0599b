file(GLOB BDFLAT_KERNELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bdflat_kernels STATIC ${BDFLAT_KERNELS_SOURCES})
bdflat_unity(bdflat_kernels)
add_library(bdflat::kernels ALIAS bdflat_kernels)
# In the build tree the repository root; installed, the public headers (include/bdflat/ holds
# ipm/ and kernels/ with the same sub-paths, so their own includes resolve unchanged).
target_include_directories(bdflat_kernels PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/bdflat>)
set_target_properties(bdflat_kernels PROPERTIES EXPORT_NAME kernels)
target_link_libraries(bdflat_kernels PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD
  PRIVATE bdflat_warnings)
# BLAS (dgemm) for our supernodal LDL' (supernodal_ldl_numeric.cpp); the same libblas.so.3
# CHOLMOD uses (OpenBLAS through Debian's alternatives, tools/setup.sh).
find_package(BLAS REQUIRED)
target_link_libraries(bdflat_kernels PUBLIC BLAS::BLAS)
# MUMPS (Debian libmumps-seq-dev): sequential LDL' for the quasidefinite KKT path.
find_path(BDFLAT_MUMPS_INCLUDE dmumps_c.h REQUIRED)
find_library(BDFLAT_DMUMPS_LIB dmumps_seq REQUIRED)
find_library(BDFLAT_MUMPS_COMMON_LIB mumps_common_seq REQUIRED)
find_library(BDFLAT_MPISEQ_LIB mpiseq_seq REQUIRED)
find_library(BDFLAT_PORD_LIB pord_seq REQUIRED)
target_include_directories(bdflat_kernels PRIVATE ${BDFLAT_MUMPS_INCLUDE}
  ${BDFLAT_MUMPS_INCLUDE}/mumps_seq)
target_link_libraries(bdflat_kernels PRIVATE ${BDFLAT_DMUMPS_LIB} ${BDFLAT_MUMPS_COMMON_LIB}
  ${BDFLAT_PORD_LIB} ${BDFLAT_MPISEQ_LIB})
# Our parallel loops run on kernels/thread_pool.cpp's std::threads (no OpenMP: libgomp's
# workers spin between regions unless the environment says otherwise, issue 14).
target_link_libraries(bdflat_kernels PUBLIC Threads::Threads)
