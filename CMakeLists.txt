cmake_minimum_required(VERSION 3.25)
project(csmfrac VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CSMFRAC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CSMFRAC_WERROR "Treat warnings as errors" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)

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
add_library(csmfrac_lib STATIC ${CSMFRAC_SOURCES})
# The eight-lane rotation extraction: square roots without errno (so they
# become one vector instruction; the values are the same), no contraction
# into FMA (it would round differently from the scalar code), and no
# warning about vector arguments of its inlined helpers.
set_source_files_properties(src/core/rotation_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
set_target_properties(csmfrac_lib PROPERTIES OUTPUT_NAME csmfrac)
add_library(csmfrac::csmfrac ALIAS csmfrac_lib)
target_include_directories(csmfrac_lib
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${TETGEN_INCLUDE_DIR})
target_compile_definitions(csmfrac_lib PRIVATE TETLIBRARY)
# No fused multiply-add contraction anywhere (on a target with FMA it would
# round differently from the eight-lane rotations and break bit-identity
# between the sweeps' paths; on baseline x86-64 it changes nothing).
target_compile_options(csmfrac_lib PRIVATE -ffp-contract=off)
target_link_libraries(csmfrac_lib
  PUBLIC OpenMP::OpenMP_CXX
  PRIVATE csmfrac_warnings Eigen3::Eigen nlohmann_json::nlohmann_json ${TETGEN_LIBRARY})

# Rendering (offscreen through EGL, and the viewer): OpenGL 3.3 core from
# glvnd's libOpenGL, EGL, stb's image writer (Debian's libstb).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
file(GLOB CSMFRAC_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp)
add_library(csmfrac_render STATIC ${CSMFRAC_RENDER_SOURCES})
target_include_directories(csmfrac_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(csmfrac_render
  PUBLIC csmfrac::csmfrac Eigen3::Eigen OpenGL::OpenGL OpenGL::EGL PkgConfig::STB
  PRIVATE csmfrac_warnings)

# The viewer (csmfrac view): GLFW and Dear ImGui from Debian. libimgui-dev
# ships ImGui's GLFW and OpenGL 3 backends as sources; they are compiled here.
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

file(GLOB CSMFRAC_APP_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/csmfrac/*.cpp)
add_executable(csmfrac_cli ${CSMFRAC_APP_SOURCES})
set_target_properties(csmfrac_cli PROPERTIES OUTPUT_NAME csmfrac)
target_include_directories(csmfrac_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(csmfrac_cli PRIVATE csmfrac::csmfrac csmfrac_render csmfrac_imgui_backends csmfrac_warnings
  CLI11::CLI11 nlohmann_json::nlohmann_json)

# Micro-benchmarks (Google Benchmark, Debian's libbenchmark-dev): run by
# `make bench`, never by ctest except for one quick smoke run below.
option(CSMFRAC_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
if(CSMFRAC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(csmfrac_bench bench/micro_benchmarks.cpp)
  target_include_directories(csmfrac_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(csmfrac_bench PRIVATE CSMFRAC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(csmfrac_bench PRIVATE csmfrac::csmfrac csmfrac_warnings benchmark::benchmark)
endif()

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

if(CSMFRAC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE CSMFRAC_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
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
  add_test(NAME example_hello_fracture COMMAND hello_fracture)
  # The soak's short version: 300 frames of dragged cube_pull and a bar of
  # about 5000 tets pulled apart, the invariants asserted (about 10 s).
  add_test(NAME soak_short COMMAND csmfrac_soak --frames 300 --big-tets 5000 --big-frames 240 --hang-seconds 120)
  set_tests_properties(soak_short PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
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
option(CSMFRAC_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
add_subdirectory(fuzz)
