# Install and export: headers under include/bdflat/ (the public API plus the ipm/ and
# kernels/ headers it includes, with the same sub-paths), the static libraries, the CLI,
# lib/cmake/bdflat/bdflatConfig.cmake (+ version file) with two export sets
#   bdflatIpmTargets: bdflat::ipm (+ bdflat::kernels) — the solver alone, no mesh code
#   bdflatTargets:    bdflat::bdflat (the parametrizer) and the core modules it links
# and lib/pkgconfig/bdflat.pc, bdflat-ipm.pc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(BDFLAT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bdflat)

install(TARGETS bdflat_kernels bdflat_ipm bdflat_warnings EXPORT bdflatIpmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT bdflatIpmTargets NAMESPACE bdflat:: DESTINATION ${BDFLAT_CMAKE_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/bdflat/ipm.h DESTINATION include/bdflat)
foreach(h problem settings result status solver cbf)
  install(FILES ${PROJECT_SOURCE_DIR}/ipm/${h}.h DESTINATION include/bdflat/ipm)
endforeach()
foreach(h expected spd_factorization)
  install(FILES ${PROJECT_SOURCE_DIR}/kernels/${h}.h DESTINATION include/bdflat/kernels)
endforeach()

set(BDFLAT_CORE_LIBS "")
if(BDFLAT_BUILD_CORE)
  # Link order (dependents first); only the modules with sources are libraries.
  foreach(m api pipeline cone_placement io scp variants cetm flatten layout curvature metric mesh)
    set_target_properties(bdflat_core_${m} PROPERTIES EXPORT_NAME core_${m})
    list(APPEND BDFLAT_CORE_LIBS "-lbdflat_core_${m}")
  endforeach()
  set_target_properties(bdflat_core_api PROPERTIES EXPORT_NAME bdflat)
  install(TARGETS bdflat_core_api bdflat_core_pipeline bdflat_core_cone_placement bdflat_core_io bdflat_core_scp
    bdflat_core_variants bdflat_core_cetm bdflat_core_flatten bdflat_core_layout bdflat_core_curvature
    bdflat_core_metric bdflat_core_mesh EXPORT bdflatTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT bdflatTargets NAMESPACE bdflat:: DESTINATION ${BDFLAT_CMAKE_DIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/bdflat/bdflat.h DESTINATION include/bdflat)
endif()
if(BDFLAT_BUILD_TOOLS)
  install(TARGETS bdflat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

configure_package_config_file(${PROJECT_SOURCE_DIR}/tools/cmake/bdflatConfig.cmake.in
  ${PROJECT_BINARY_DIR}/bdflatConfig.cmake INSTALL_DESTINATION ${BDFLAT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bdflatConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bdflatConfig.cmake
  ${PROJECT_BINARY_DIR}/bdflatConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/tools/cmake/FindCHOLMOD.cmake DESTINATION ${BDFLAT_CMAKE_DIR})

# pkg-config: the same link lines as the CMake targets (static libraries first, then the
# system libraries they need, as found here).
find_package(BLAS REQUIRED)  # BLAS_LIBRARIES (kernels/ found it in its own scope)
set(_sys "")
if(CHOLMOD_LIBRARY)
  list(APPEND _sys ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
else()
  list(APPEND _sys -lcholmod -lsuitesparseconfig)
endif()
list(APPEND _sys ${BDFLAT_DMUMPS_LIB} ${BDFLAT_MUMPS_COMMON_LIB} ${BDFLAT_PORD_LIB}
  ${BDFLAT_MPISEQ_LIB} ${BLAS_LIBRARIES})
list(APPEND _sys ${CMAKE_THREAD_LIBS_INIT})  # std::thread (kernels/thread_pool.cpp)
list(JOIN _sys " " BDFLAT_PC_SYSTEM_LIBS)
list(JOIN BDFLAT_CORE_LIBS " " BDFLAT_PC_CORE_LIBS)
foreach(pc bdflat bdflat-ipm)
  configure_file(${PROJECT_SOURCE_DIR}/tools/cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
