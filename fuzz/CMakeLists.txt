# Fuzz targets of the readers, the scene parser and --set (fuzz/README.md).
# Each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput and is built twice:
#  - always (with the tests): fuzz_replay_<name>, the target with
#    replay_main.cpp, run by ctest over the target's seed and regression
#    corpora with the normal compiler and no libFuzzer;
#  - with -DCSMFRAC_FUZZ=ON (clang only; `make fuzz`): fuzz_<name>, linked
#    with libFuzzer, ASan and UBSan, and the library instrumented for
#    coverage.
set(CSMFRAC_FUZZ_TARGETS obj stl ply tetgen gmsh scene overrides)

add_library(csmfrac_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(csmfrac_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(csmfrac_fuzz_support PUBLIC csmfrac::csmfrac PRIVATE csmfrac_warnings)

if(CSMFRAC_BUILD_TESTS)
  foreach(name IN LISTS CSMFRAC_FUZZ_TARGETS)
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE csmfrac_fuzz_support csmfrac_warnings)
    add_test(NAME fuzz_replay_${name}
      COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    # A replay of a few hundred small files takes well under a second; a
    # reader that hangs on one of them fails here instead of stalling ctest.
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 60 ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endforeach()
endif()

if(CSMFRAC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CSMFRAC_FUZZ needs clang for libFuzzer (found ${CMAKE_CXX_COMPILER_ID}): configure with "
      "-DCMAKE_CXX_COMPILER=clang++-14, as `make fuzz` does")
  endif()
  # UBSan must stop at its first report, or libFuzzer would never see it.
  set(CSMFRAC_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # Coverage feedback from the library itself (the readers live there), and
  # the sanitizer runtimes for whatever links it.
  target_compile_options(csmfrac_lib PRIVATE -fsanitize=fuzzer-no-link ${CSMFRAC_FUZZ_SANITIZERS})
  target_link_options(csmfrac_lib INTERFACE ${CSMFRAC_FUZZ_SANITIZERS})
  target_compile_options(csmfrac_fuzz_support PRIVATE -fsanitize=fuzzer-no-link ${CSMFRAC_FUZZ_SANITIZERS})
  # clang refuses the eight-lane rotations' 32-byte vector arguments without
  # AVX ("changes the ABI"; gcc only warns, -Wno-psabi). No fuzz target
  # reaches that code, so AVX for that one file costs nothing here.
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/core/rotation_batch.cpp DIRECTORY ${PROJECT_SOURCE_DIR}
    APPEND PROPERTY COMPILE_OPTIONS -mavx)
  add_custom_target(csmfrac_fuzzers)
  foreach(name IN LISTS CSMFRAC_FUZZ_TARGETS)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${CSMFRAC_FUZZ_SANITIZERS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${CSMFRAC_FUZZ_SANITIZERS})
    target_link_libraries(fuzz_${name} PRIVATE csmfrac_fuzz_support csmfrac_warnings)
    add_dependencies(csmfrac_fuzzers fuzz_${name})
  endforeach()
endif()
