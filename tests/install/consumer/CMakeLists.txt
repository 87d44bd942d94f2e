# The outside project of the install test (tests/install/run.sh): links
# csmfrac::csmfrac, found either as an installed package (default) or from
# a source tree with -DCSMFRAC_SOURCE=DIR (add_subdirectory, without the renderer and
# the viewer: the library and the tool on the core dependencies only).
cmake_minimum_required(VERSION 3.25)
project(csmfrac_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(CSMFRAC_SOURCE)
  set(CSMFRAC_BUILD_RENDER OFF CACHE BOOL "" FORCE)
  set(CSMFRAC_BUILD_VIEWER OFF CACHE BOOL "" FORCE)
  add_subdirectory(${CSMFRAC_SOURCE} csmfrac)
else()
  find_package(csmfrac 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE csmfrac::csmfrac)
