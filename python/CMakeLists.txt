# The Python module `csmfrac` (docs/python.md): pybind11 from Debian
# (pybind11-dev), built for Debian's /usr/bin/python3 with numpy, into
# build/python/ (PYTHONPATH=build/python python3 -c "import csmfrac").
# (The top-level CMakeLists.txt points Python3_EXECUTABLE at /usr/bin/python3.)
# Without them the rest builds, and says what the module needs.
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
  message(WARNING "csmfrac: the Python module is not built: it needs python3-dev and pybind11-dev "
    "(bash scripts/install-deps.sh installs them; -DCSMFRAC_BUILD_PYTHON=OFF silences this)")
  return()
endif()
# NO_EXTRAS: no link-time optimization (a thin wrapper gains nothing from it,
# and GCC warns about its serial LTRANS jobs).
pybind11_add_module(csmfrac_python NO_EXTRAS csmfrac_module.cpp)
set_target_properties(csmfrac_python PROPERTIES OUTPUT_NAME csmfrac
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(csmfrac_python PRIVATE csmfrac_pic csmfrac_warnings)

if(CSMFRAC_BUILD_TESTS)
  # pytest (python3-pytest) against the module just built, in make test.
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CSMFRAC_SOURCE_DIR=${CMAKE_SOURCE_DIR};OMP_WAIT_POLICY=passive"
    TIMEOUT 600)
endif()
