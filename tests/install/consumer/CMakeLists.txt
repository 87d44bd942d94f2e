# The outside project of the install test (tests/install/run.sh): links
# csmfrac::csmfrac, found either as an installed package (default) or from
# a source tree with -DCSMFRAC_SOURCE=DIR (add_subdirectory with its defaults, which
# leave out the renderer and the viewer, plus the tool).
cmake_minimum_required(VERSION 3.25)
project(csmfrac_consumer LANGUAGES CXX)
# No C++ standard set here: csmfrac::csmfrac requires C++20 itself.
if(CSMFRAC_SOURCE)
  # The defaults of a subproject leave out the renderer and the viewer;
  # the tool is asked for, to check it builds without them.
  set(CSMFRAC_BUILD_TOOL ON CACHE BOOL "" FORCE)
  add_subdirectory(${CSMFRAC_SOURCE} csmfrac)
else()
  find_package(csmfrac 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE csmfrac::csmfrac)
