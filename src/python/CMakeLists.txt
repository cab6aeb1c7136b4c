# The Python module (docs/python.md): _rendeq (C++, pybind11) inside the package rendeq, assembled in
# ${CMAKE_BINARY_DIR}/python/rendeq for the tests (PYTHONPATH); `pip install .` (setup.py) installs it
# with the component `python`.
# Built for Debian's interpreter, /usr/bin/python3 (what a fresh Debian 12 has as python3), not the
# first python3 on PATH (which may be another installation without numpy).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "rendeq: pybind11 not found (Debian: pybind11-dev python3-pybind11): no Python module")
  return()
endif()
message(STATUS "rendeq: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# A static library linked into a shared module must be position independent.
set_target_properties(rendeq_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(RENDEQ_PY_DIR ${CMAKE_BINARY_DIR}/python/rendeq)
file(GLOB RENDEQ_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_rendeq NO_EXTRAS ${RENDEQ_PY_SOURCES})  # NO_EXTRAS: no LTO (its serial-link warning)
target_link_libraries(_rendeq PRIVATE rendeq_lib)
target_include_directories(_rendeq PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(_rendeq PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RENDEQ_PY_DIR})
# Into the package directory setup.py names as the prefix; not part of a plain cmake --install.
install(TARGETS _rendeq LIBRARY DESTINATION . COMPONENT python EXCLUDE_FROM_ALL)
# The pure-Python part of the package, copied beside the module (re-copied when it changes).
file(GLOB RENDEQ_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rendeq/*.py)
foreach(f ${RENDEQ_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${RENDEQ_PY_DIR}/${name} COPYONLY)
endforeach()

if(BUILD_TESTING)
  # tests/python (pytest from Debian's python3-pytest), run by ctest like the Catch2 tests.
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;RENDEQ_BINARY=$<TARGET_FILE:rendeq>;RENDEQ_SOURCE_DIR=${PROJECT_SOURCE_DIR};RENDEQ_ARTIFACT_DIR=${CMAKE_BINARY_DIR}/test-artifacts")
endif()
