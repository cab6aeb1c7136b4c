find_package(Catch2 REQUIRED)
include(Catch)
file(GLOB RENDEQ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rendeq_tests ${RENDEQ_TEST_SOURCES})
target_link_libraries(rendeq_tests PRIVATE rendeq_lib Catch2::Catch2)
target_compile_definitions(rendeq_tests PRIVATE RENDEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RENDEQ_BINARY="$<TARGET_FILE:rendeq>")
add_dependencies(rendeq_tests rendeq)
if(RENDEQ_SANITIZE)
  # The sanitizer build runs only the labelled subset (Catch2 tag [sanitize]: loaders, BRDFs, tiny
  # renders): ctest -L sanitize (scripts/ci-extra.sh).
  catch_discover_tests(rendeq_tests TEST_SPEC "[sanitize]" PROPERTIES LABELS sanitize)
else()
  catch_discover_tests(rendeq_tests)
endif()
if(RENDEQ_MPIEXEC)
  target_compile_definitions(rendeq_tests PRIVATE RENDEQ_MPIEXEC="${RENDEQ_MPIEXEC}")
endif()
# The install (docs/python.md, "Installing"): cmake --install into a temporary prefix, the installed
# binary rendering and plotting without the source tree's scripts.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# The pip install of the Python package into a temporary prefix, from this build (no second build).
if(TARGET _rendeq)
  add_test(NAME pip_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()
