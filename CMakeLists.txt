cmake_minimum_required(VERSION 3.25)
project(csmfrac VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# What to build besides the library. In a build of csmfrac itself
# everything is on by default; in a parent project that adds it with
# add_subdirectory, only the library, which needs only Eigen, TetGen,
# nlohmann-json, TinyGLTF, zlib and OpenMP (the tool adds CLI11; the renderer OpenGL, EGL
# and stb; the viewer GLFW and Dear ImGui). The tests need every part, so
# they default to on only where every part is built.
option(CSMFRAC_BUILD_RENDER "Build the offscreen renderer (csmfrac render; EGL, OpenGL, stb)" ${PROJECT_IS_TOP_LEVEL})
option(CSMFRAC_BUILD_VIEWER "Build the interactive viewer (csmfrac view; GLFW, Dear ImGui; needs the renderer)"
  ${PROJECT_IS_TOP_LEVEL})
option(CSMFRAC_BUILD_TOOL "Build the csmfrac command-line tool (CLI11)" ${PROJECT_IS_TOP_LEVEL})
set(CSMFRAC_EVERY_PART OFF)
if(PROJECT_IS_TOP_LEVEL AND CSMFRAC_BUILD_RENDER AND CSMFRAC_BUILD_VIEWER AND CSMFRAC_BUILD_TOOL)
  set(CSMFRAC_EVERY_PART ON)
endif()
option(CSMFRAC_BUILD_TESTS "Build the GoogleTest suite (needs the renderer, the viewer and the tool)"
  ${CSMFRAC_EVERY_PART})
option(CSMFRAC_BUILD_EXAMPLES "Build the examples and the soak run" ${PROJECT_IS_TOP_LEVEL})
option(CSMFRAC_BUILD_PYTHON "Build the Python module csmfrac (pybind11, numpy; build/python/)" ${PROJECT_IS_TOP_LEVEL})
option(CSMFRAC_INSTALL "Install the library, headers, tool and package files with cmake --install"
  ${PROJECT_IS_TOP_LEVEL})
option(CSMFRAC_WERROR "Treat warnings as errors" OFF)
if(CSMFRAC_BUILD_VIEWER AND NOT CSMFRAC_BUILD_RENDER)
  message(FATAL_ERROR "CSMFRAC_BUILD_VIEWER needs CSMFRAC_BUILD_RENDER: the viewer draws with the renderer")
endif()
if(CSMFRAC_BUILD_TESTS AND NOT (CSMFRAC_BUILD_RENDER AND CSMFRAC_BUILD_VIEWER AND CSMFRAC_BUILD_TOOL))
  message(FATAL_ERROR "CSMFRAC_BUILD_TESTS needs CSMFRAC_BUILD_RENDER, CSMFRAC_BUILD_VIEWER and CSMFRAC_BUILD_TOOL "
    "(the suite tests them too); configure with -DCSMFRAC_BUILD_TESTS=OFF for a library-only build")
endif()

include(GNUInstallDirs)
# Every Python this build uses (the module, its tests, the code-shape check)
# is Debian's /usr/bin/python3, the one python3-numpy and pybind11-dev are
# for, not a pyenv or venv python that is first on the PATH.
if(PROJECT_IS_TOP_LEVEL AND NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python csmfrac builds its module for and tests with")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
if(CSMFRAC_BUILD_TOOL OR CSMFRAC_BUILD_EXAMPLES)
  find_package(CLI11 REQUIRED)
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
# glTF output: TinyGLTF (Debian's libtinygltf-dev), header only, compiled
# into the library in one file (src/io/tinygltf_impl.cpp).
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
# Compressed VTU frames.
find_package(ZLIB REQUIRED)

add_library(csmfrac_warnings INTERFACE)
target_compile_options(csmfrac_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(CSMFRAC_WERROR)
  target_compile_options(csmfrac_warnings INTERFACE -Werror)
endif()

# One library; sources are grouped by folder (core, mesh, sim, io), one
# concept per file. The glob re-runs at build time so new files are picked up.
file(GLOB_RECURSE CSMFRAC_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER CSMFRAC_SOURCES EXCLUDE REGEX "/src/render/")  # the rendering library, below
list(FILTER CSMFRAC_SOURCES EXCLUDE REGEX "/src/gpu/")  # the GPU backend, below

# The GPU backend (solver.backend "vulkan", docs/gpu.md): Vulkan compute,
# its shaders compiled by glslc at build time and embedded in the library.
# AUTO builds it where the Vulkan headers and loader and glslc are found
# (scripts/install-deps.sh installs them); ON requires them; OFF leaves it
# out (the backend then says it was not built).
set(CSMFRAC_VULKAN AUTO CACHE STRING "Build the Vulkan GPU backend: AUTO, ON or OFF")
set_property(CACHE CSMFRAC_VULKAN PROPERTY STRINGS AUTO ON OFF)
set(CSMFRAC_HAS_VULKAN OFF)
if(NOT CSMFRAC_VULKAN STREQUAL "OFF")
  find_package(Vulkan COMPONENTS glslc)
  if(Vulkan_FOUND AND Vulkan_glslc_FOUND)
    set(CSMFRAC_HAS_VULKAN ON)
  elseif(CSMFRAC_VULKAN STREQUAL "ON")
    message(FATAL_ERROR "CSMFRAC_VULKAN=ON needs the Vulkan headers and loader (libvulkan-dev) and glslc "
      "(glslc): run scripts/install-deps.sh, or configure with -DCSMFRAC_VULKAN=OFF")
  else()
    message(STATUS "csmfrac: the Vulkan GPU backend is not built (no Vulkan headers or glslc found)")
  endif()
endif()
if(CSMFRAC_HAS_VULKAN)
  set(CSMFRAC_SHADER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src/gpu/shaders)
  file(GLOB CSMFRAC_SHADER_INCLUDES CONFIGURE_DEPENDS ${CSMFRAC_SHADER_DIR}/*.glsl)
  set(CSMFRAC_SPIRV_INCLUDES)
  foreach(shader fit gather colored motion)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/shaders/${shader}.spv.inc)
    add_custom_command(OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
      COMMAND Vulkan::glslc --target-env=vulkan1.1 -O -I ${CSMFRAC_SHADER_DIR} -mfmt=c
              ${CSMFRAC_SHADER_DIR}/${shader}.comp -o ${out}
      DEPENDS ${CSMFRAC_SHADER_DIR}/${shader}.comp ${CSMFRAC_SHADER_INCLUDES}
      COMMENT "glslc ${shader}.comp" VERBATIM)
    list(APPEND CSMFRAC_SPIRV_INCLUDES ${out})
  endforeach()
  add_custom_target(csmfrac_shaders DEPENDS ${CSMFRAC_SPIRV_INCLUDES})
  file(GLOB CSMFRAC_GPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/gpu/vulkan_*.cpp)
else()
  set(CSMFRAC_GPU_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/gpu/gpu_not_built.cpp)
endif()
list(APPEND CSMFRAC_SOURCES ${CSMFRAC_GPU_SOURCES})
# The eight-lane rotation extraction: square roots without errno (so they
# become one vector instruction; the values are the same), no contraction
# into FMA (it would round differently from the scalar code), and no
# warning about vector arguments of its inlined helpers.
set_source_files_properties(src/core/rotation_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
# TinyGLTF's own code: its warnings are not ours to fix.
set_source_files_properties(src/io/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
# What every build of the library's sources gets: csmfrac_lib, and the
# position-independent copy the Python module links (below).
function(csmfrac_library_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)  # the public headers use std::span, defaulted ==
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${TETGEN_INCLUDE_DIR} ${TINYGLTF_INCLUDE_DIR})
  target_compile_definitions(${target} PRIVATE TETLIBRARY)
  # No fused multiply-add contraction anywhere (on a target with FMA it
  # would round differently from the eight-lane rotations and break
  # bit-identity between the sweeps' paths; on baseline x86-64 it changes
  # nothing).
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  # Header-only and build-only dependencies stay out of the installed
  # target; TetGen, OpenMP and zlib are what a program linking the static
  # library needs (csmfracConfig.cmake finds OpenMP and zlib again).
  target_link_libraries(${target}
    PUBLIC OpenMP::OpenMP_CXX ${TETGEN_LIBRARY} ZLIB::ZLIB
    PRIVATE $<BUILD_INTERFACE:csmfrac_warnings> $<BUILD_INTERFACE:Eigen3::Eigen>
            $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
  if(CSMFRAC_HAS_VULKAN)
    add_dependencies(${target} csmfrac_shaders)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/shaders)
    target_link_libraries(${target} PUBLIC Vulkan::Vulkan)
  endif()
endfunction()
add_library(csmfrac_lib STATIC ${CSMFRAC_SOURCES})
set_target_properties(csmfrac_lib PROPERTIES OUTPUT_NAME csmfrac EXPORT_NAME csmfrac)
add_library(csmfrac::csmfrac ALIAS csmfrac_lib)
csmfrac_library_settings(csmfrac_lib)
# The Python module is a shared object, so it links a position-independent
# build of the same sources. The library itself is not built so, to keep
# the executables' code as it was measured: one -fPIC
# -fno-semantic-interposition build ran cube_pull at 12.2 ms/frame against
# 9.7 (docs/performance.md); this plain -fPIC copy measured the same as the
# library.
if(CSMFRAC_BUILD_PYTHON)
  add_library(csmfrac_pic STATIC EXCLUDE_FROM_ALL ${CSMFRAC_SOURCES})
  set_target_properties(csmfrac_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
  csmfrac_library_settings(csmfrac_pic)
endif()

# Rendering (offscreen through EGL, and the viewer): OpenGL 3.3 core from
# glvnd's libOpenGL, EGL, stb's image writer (Debian's libstb).
if(CSMFRAC_BUILD_RENDER)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
  file(GLOB CSMFRAC_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp)
  add_library(csmfrac_render STATIC ${CSMFRAC_RENDER_SOURCES})
  target_include_directories(csmfrac_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(csmfrac_render
    PUBLIC csmfrac::csmfrac Eigen3::Eigen OpenGL::OpenGL OpenGL::EGL PkgConfig::STB
    PRIVATE csmfrac_warnings)
endif()

# The viewer (csmfrac view): GLFW and Dear ImGui from Debian. libimgui-dev
# ships ImGui's GLFW and OpenGL 3 backends as sources; they are compiled here.
if(CSMFRAC_BUILD_VIEWER)
  find_package(glfw3 3.3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  find_path(IMGUI_BACKEND_SOURCES imgui_impl_glfw.cpp
    PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
  if(NOT IMGUI_BACKEND_SOURCES)
    message(FATAL_ERROR "ImGui's backend sources (imgui_impl_glfw.cpp, imgui_impl_opengl3.cpp) were not found in "
      "/usr/share/doc/libimgui-dev/examples/backends: install libimgui-dev (scripts/install-deps.sh), and keep "
      "/usr/share/doc when the system excludes documentation (dpkg path-exclude)")
  endif()
  add_library(csmfrac_imgui_backends STATIC
    ${IMGUI_BACKEND_SOURCES}/imgui_impl_glfw.cpp ${IMGUI_BACKEND_SOURCES}/imgui_impl_opengl3.cpp)
  target_include_directories(csmfrac_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
  target_link_libraries(csmfrac_imgui_backends PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
endif()

# The tool: `render` and `view` only where their parts are built
# (CSMFRAC_WITH_RENDER, CSMFRAC_WITH_VIEWER).
if(CSMFRAC_BUILD_TOOL)
  file(GLOB CSMFRAC_APP_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/apps/csmfrac/*.cpp)
  set(CSMFRAC_APP_LIBRARIES csmfrac::csmfrac csmfrac_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
  set(CSMFRAC_APP_DEFINITIONS "")
  foreach(part IN ITEMS "RENDER;render_command;csmfrac_render" "VIEWER;view_command;csmfrac_imgui_backends")
    list(GET part 0 name)
    list(GET part 1 source)
    list(GET part 2 library)
    if(CSMFRAC_BUILD_${name})
      list(APPEND CSMFRAC_APP_LIBRARIES ${library})
      list(APPEND CSMFRAC_APP_DEFINITIONS CSMFRAC_WITH_${name}=1)
    else()
      list(REMOVE_ITEM CSMFRAC_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/apps/csmfrac/${source}.cpp)
    endif()
  endforeach()
  add_executable(csmfrac_cli ${CSMFRAC_APP_SOURCES})
  set_target_properties(csmfrac_cli PROPERTIES OUTPUT_NAME csmfrac)
  target_include_directories(csmfrac_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(csmfrac_cli PRIVATE ${CSMFRAC_APP_LIBRARIES})
  target_compile_definitions(csmfrac_cli PRIVATE ${CSMFRAC_APP_DEFINITIONS})
endif()

# Micro-benchmarks (Google Benchmark, Debian's libbenchmark-dev): run by
# `make bench`, never by ctest except for one quick smoke run below.
option(CSMFRAC_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
if(CSMFRAC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(csmfrac_bench bench/micro_benchmarks.cpp)
  target_include_directories(csmfrac_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(csmfrac_bench PRIVATE CSMFRAC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(csmfrac_bench PRIVATE csmfrac::csmfrac csmfrac_warnings benchmark::benchmark)
endif()

if(CSMFRAC_BUILD_EXAMPLES)
  add_executable(hello_fracture examples/hello_fracture.cpp)
  target_link_libraries(hello_fracture PRIVATE csmfrac::csmfrac csmfrac_warnings)

  # The soak (make soak; its short version is a ctest below): long runs with
  # seeded random drags, the world invariants asserted and the health
  # reported every 100 frames (bench/soak.cpp). It reads src/ internals
  # (HealthWatch, brokenInvariant) like the benchmarks do.
  add_executable(csmfrac_soak bench/soak.cpp bench/soak_drags.cpp)
  target_include_directories(csmfrac_soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(csmfrac_soak PRIVATE CSMFRAC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(csmfrac_soak PRIVATE csmfrac::csmfrac csmfrac_warnings CLI11::CLI11)
endif()

if(CSMFRAC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE CSMFRAC_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  list(FILTER CSMFRAC_TEST_SOURCES EXCLUDE REGEX "/tests/install/")  # an outside project's
  add_executable(csmfrac_tests ${CSMFRAC_TEST_SOURCES})
  target_include_directories(csmfrac_tests PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_compile_definitions(csmfrac_tests PRIVATE
    CSMFRAC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    CSMFRAC_CLI_PATH="$<TARGET_FILE:csmfrac_cli>")
  target_link_libraries(csmfrac_tests PRIVATE csmfrac::csmfrac csmfrac_render csmfrac_warnings
    GTest::gtest_main Eigen3::Eigen nlohmann_json::nlohmann_json)
  add_dependencies(csmfrac_tests csmfrac_cli)
  include(GoogleTest)
  # Passive OpenMP waits: `ctest -j` runs tests side by side on every core,
  # and spinning threads of one test then starve the others (a coloured
  # sweep on 2 threads took 10.5 s instead of 0.23 s). Results do not depend
  # on it.
  gtest_discover_tests(csmfrac_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  if(CSMFRAC_BUILD_EXAMPLES)
  add_test(NAME example_hello_fracture COMMAND hello_fracture)
  # The soak's short version: 300 frames of dragged cube_pull and a bar of
  # about 5000 tets pulled apart, the invariants asserted (about 10 s).
  add_test(NAME soak_short COMMAND csmfrac_soak --frames 300 --big-tets 5000 --big-frames 240 --hang-seconds 120)
  # About 11 s in a release build; make test-asan raises the limit (ASan
  # runs it ten to twenty times slower, more on a loaded machine).
  set(CSMFRAC_SOAK_TEST_TIMEOUT 300 CACHE STRING "Seconds soak_short may take before ctest stops it")
  set_tests_properties(soak_short PROPERTIES TIMEOUT ${CSMFRAC_SOAK_TEST_TIMEOUT} ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endif()
  # csmfrac as an outside project uses it (tests/install/run.sh): installed
  # and found by find_package and by pkg-config; and added by
  # add_subdirectory without the renderer and the viewer (this one builds
  # the library again, a minute or two).
  # With this build's CMake, compiler and generator.
  set(CSMFRAC_INSTALL_TEST_ENV ${CMAKE_COMMAND} -E env CMAKE=${CMAKE_COMMAND} CXX=${CMAKE_CXX_COMPILER}
    "GENERATOR=${CMAKE_GENERATOR}")
  add_test(NAME install_package COMMAND ${CSMFRAC_INSTALL_TEST_ENV} bash
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/run.sh package
    ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test/package)
  add_test(NAME library_only_build COMMAND ${CSMFRAC_INSTALL_TEST_ENV} bash
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/run.sh subdirectory
    ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test/subdirectory)
  set_tests_properties(install_package library_only_build PROPERTIES TIMEOUT 900)
  # No function in src/ over about 80 lines and no file over 400, but for
  # the few the script names with a reason.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME code_shape COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check-code-shape.py
             ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  if(CSMFRAC_BUILD_BENCH)
    # The benchmarks run (each once, on the small meshes) and report JSON;
    # no timing is checked.
    add_test(NAME bench_smoke COMMAND csmfrac_bench
      "--benchmark_filter=Rotation|Sweep(GaussSeidel|Jacobi)/0|EdgeSplit"
      --benchmark_min_time=0.001 --benchmark_format=json)
    set_tests_properties(bench_smoke PROPERTIES PASS_REGULAR_EXPRESSION "\"time_per_member\"")
  endif()

  # The math in src/core must stay valid CUDA device code. Where nvcc is
  # installed (no GPU needed) ctest compiles it; elsewhere the test reports
  # itself skipped with the reason.
  find_program(CSMFRAC_NVCC nvcc PATHS /usr/local/cuda/bin)
  if(CSMFRAC_NVCC)
    add_test(NAME core_math_compiles_for_device
      COMMAND ${CSMFRAC_NVCC} -std=c++20 --expt-relaxed-constexpr
        -I${CMAKE_CURRENT_SOURCE_DIR}/src -I${CMAKE_CURRENT_SOURCE_DIR}/include
        -c ${CMAKE_CURRENT_SOURCE_DIR}/tests/gpu/device_math_check.cu
        -o ${CMAKE_CURRENT_BINARY_DIR}/device_math_check.o)
  else()
    add_test(NAME core_math_compiles_for_device
      COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: nvcc not found, device compile check not run")
    set_tests_properties(core_math_compiles_for_device PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED")
  endif()
endif()

# Fuzzing (fuzz/README.md): replaying the fuzz corpora is part of the test
# suite in every build; -DCSMFRAC_FUZZ=ON (clang; `make fuzz`) adds the
# libFuzzer targets themselves.
if(CSMFRAC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

option(CSMFRAC_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(CSMFRAC_BUILD_TESTS OR CSMFRAC_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installing (cmake --install build --prefix P): the library and its public
# headers, the tool, csmfracConfig.cmake with the exported target
# csmfrac::csmfrac (find_package(csmfrac)), and csmfrac.pc for pkg-config.
if(CSMFRAC_INSTALL)
  install(TARGETS csmfrac_lib EXPORT csmfracTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/csmfrac DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(CSMFRAC_BUILD_TOOL)
    install(TARGETS csmfrac_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  set(CSMFRAC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/csmfrac)
  install(EXPORT csmfracTargets NAMESPACE csmfrac:: FILE csmfracTargets.cmake DESTINATION ${CSMFRAC_CMAKE_DIR})
  include(CMakePackageConfigHelpers)
  set(CSMFRAC_FIND_GPU "")
  if(CSMFRAC_HAS_VULKAN)
    set(CSMFRAC_FIND_GPU "find_dependency(Vulkan)")
  endif()
  configure_package_config_file(cmake/csmfracConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/csmfracConfig.cmake
    INSTALL_DESTINATION ${CSMFRAC_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/csmfracConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/csmfracConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/csmfracConfigVersion.cmake
    DESTINATION ${CSMFRAC_CMAKE_DIR})
  # pkg-config: a static library, so Libs carries what linking it needs
  # (TetGen, zlib, OpenMP through -fopenmp) and Cflags the C++ standard its headers use.
  get_filename_component(CSMFRAC_TETGEN_DIR ${TETGEN_LIBRARY} DIRECTORY)
  # With the GPU backend, the Vulkan loader too.
  set(CSMFRAC_PC_GPU_LIBS "")
  if(CSMFRAC_HAS_VULKAN)
    set(CSMFRAC_PC_GPU_LIBS " -lvulkan")
  endif()
  # Relocatable: the prefix is found from where the .pc file is (${pcfiledir}).
  file(RELATIVE_PATH CSMFRAC_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
  string(REGEX REPLACE "/$" "" CSMFRAC_PC_TO_PREFIX "${CSMFRAC_PC_TO_PREFIX}")
  configure_file(cmake/csmfrac.pc.in ${CMAKE_CURRENT_BINARY_DIR}/csmfrac.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/csmfrac.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
