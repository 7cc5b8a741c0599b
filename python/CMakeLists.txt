# The Python module `bdflat` (pybind11): python/bdflat/*.py plus the extension _bdflat, laid
# out in <build>/python/bdflat so PYTHONPATH=<build>/python imports it. Built against Debian's
# interpreter (/usr/bin/python3, which sees python3-numpy / scipy / pytest) when it exists.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "bdflat: Python module not built (needs Python 3 and pybind11-dev)")
  return()
endif()

set(BDFLAT_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(BDFLAT_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(bdflat_python MODULE ${_srcs})
target_link_libraries(bdflat_python PRIVATE bdflat::bdflat bdflat_warnings)
set_target_properties(bdflat_python PROPERTIES OUTPUT_NAME _bdflat
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bdflat)
file(GLOB _py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bdflat/*.py)
foreach(f ${_py})
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/bdflat/${_name} COPYONLY)
endforeach()

# Installed where the interpreter finds it under /usr/local (Debian: lib/python3.X/
# dist-packages); for another prefix: PYTHONPATH=<prefix>/lib/python3.X/dist-packages.
if(BDFLAT_INSTALL)
  set(BDFLAT_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages/bdflat)
  install(TARGETS bdflat_python LIBRARY DESTINATION ${BDFLAT_PYTHON_INSTALL_DIR})
  install(FILES ${_py} DESTINATION ${BDFLAT_PYTHON_INSTALL_DIR})
endif()
