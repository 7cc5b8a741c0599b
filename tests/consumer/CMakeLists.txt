# A project outside bdflat, built by tests/consumer/run.sh against the INSTALLED tree
# (find_package(bdflat) through CMAKE_PREFIX_PATH): the parametrizer and the solver alone.
cmake_minimum_required(VERSION 3.25)
project(bdflat_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(bdflat 0.1 REQUIRED CONFIG)

add_executable(consumer_ipm ipm_main.cpp)  # must link without the core (mesh) libraries
target_link_libraries(consumer_ipm PRIVATE bdflat::ipm)
add_executable(consumer_param param_main.cpp)
target_link_libraries(consumer_param PRIVATE bdflat::bdflat)
