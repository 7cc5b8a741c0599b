# bdflat::core: geometry, the method, the pipeline. Include root is src/.
# One static library per module folder, with the dependency edges written out
# here (they are the layering: a module may include only what it links), and
# bdflat::core = all of them. Tests link only their module.
find_package(nlohmann_json 3 REQUIRED)

function(bdflat_core_module name)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(_srcs)
    add_library(bdflat_core_${name} STATIC ${_srcs})
    target_include_directories(bdflat_core_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
    target_link_libraries(bdflat_core_${name} PUBLIC ${ARGN} PRIVATE bdflat_warnings)
    bdflat_unity(bdflat_core_${name})
  else()
    add_library(bdflat_core_${name} INTERFACE)
    target_include_directories(bdflat_core_${name} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
    target_link_libraries(bdflat_core_${name} INTERFACE ${ARGN})
  endif()
  add_library(bdflat::core_${name} ALIAS bdflat_core_${name})
endfunction()

bdflat_core_module(mesh bdflat::kernels)
bdflat_core_module(io bdflat::core_mesh nlohmann_json::nlohmann_json)
bdflat_core_module(metric bdflat::kernels)
bdflat_core_module(curvature bdflat::core_mesh bdflat::core_metric)
bdflat_core_module(cetm bdflat::core_curvature bdflat::kernels)
# Least-change flattening: Gauss-Newton on the curvature equations (CHOLMOD).
bdflat_core_module(flatten bdflat::core_curvature bdflat::kernels)
bdflat_core_module(layout bdflat::core_mesh bdflat::core_metric)
# Automatic cones: the Poisson solve on the CETM Hessian (cotangent Laplacian), io's
# Gauss-Bonnet residuals.
bdflat_core_module(cone_placement bdflat::core_cetm bdflat::core_io bdflat::kernels)
bdflat_core_module(variants bdflat::core_curvature bdflat::ipm)
bdflat_core_module(scp bdflat::core_variants bdflat::core_cetm bdflat::core_flatten bdflat::core_layout)
bdflat_core_module(pipeline bdflat::core_scp bdflat::core_io bdflat::core_cone_placement)
# The public C++ API (include/bdflat/bdflat.h) over pipeline and io: target bdflat::bdflat.
bdflat_core_module(api bdflat::core_pipeline bdflat::core_io)
target_include_directories(bdflat_core_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_compile_definitions(bdflat_core_api PRIVATE BDFLAT_VERSION="${PROJECT_VERSION}")
set_target_properties(bdflat_core_api PROPERTIES EXPORT_NAME bdflat)
add_library(bdflat::bdflat ALIAS bdflat_core_api)

add_library(bdflat_core INTERFACE)
target_link_libraries(bdflat_core INTERFACE bdflat_core_pipeline bdflat_core_io
  bdflat_core_scp bdflat_core_cone_placement bdflat_core_variants bdflat_core_cetm bdflat_core_flatten bdflat_core_layout
  bdflat_core_curvature bdflat_core_metric bdflat_core_mesh)
add_library(bdflat::core ALIAS bdflat_core)
