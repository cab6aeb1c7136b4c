cmake_minimum_required(VERSION 3.20)
project(rendeq VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Bit-identical results across kernels and thread counts need the same floating-point
# operations everywhere: no fused multiply-add contraction, no fast-math reassociation.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)

option(RENDEQ_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(RENDEQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets for the scene parser and the OBJ/MTL loader (fuzz/, docs/robustness.md). Needs
# clang and libclang-rt-14-dev; everything is instrumented for coverage, ASan and UBSan.
option(RENDEQ_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(RENDEQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RENDEQ_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
# Assimp reads PLY, STL and glTF 2.0 meshes (docs/meshes.md, "PLY, STL and glTF").
find_package(assimp REQUIRED)
# stb_image (Debian's libstb-dev: the implementation compiled into libstb) reads the image textures
# (docs/textures.md, "Reading images").
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

file(GLOB_RECURSE RENDEQ_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER RENDEQ_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
list(FILTER RENDEQ_LIB_SOURCES EXCLUDE REGEX "/src/python/")
file(GLOB RENDEQ_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_library(rendeq_lib STATIC ${RENDEQ_LIB_SOURCES})
target_include_directories(rendeq_lib PUBLIC include)
target_compile_definitions(rendeq_lib PUBLIC RENDEQ_VERSION="${PROJECT_VERSION}"
  GLM_FORCE_XYZW_ONLY)
target_link_libraries(rendeq_lib PUBLIC embree OpenEXR::OpenEXR TBB::tbb glm::glm
  nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader CLI11::CLI11 PNG::PNG)
target_link_libraries(rendeq_lib PRIVATE assimp::assimp)
target_include_directories(rendeq_lib PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(rendeq_lib PUBLIC ${STB_LIBRARY})

# MPI is optional: rendeq builds and works without it (docs/distributed.md, "MPI").
option(RENDEQ_MPI "Build with MPI support when an MPI library is found" ON)
if(RENDEQ_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "rendeq: MPI support on (${MPI_CXX_LIBRARY_VERSION_STRING})")
  target_compile_definitions(rendeq_lib PUBLIC RENDEQ_HAVE_MPI=1)
  target_link_libraries(rendeq_lib PUBLIC MPI::MPI_CXX)
  find_program(RENDEQ_MPIEXEC NAMES mpirun mpiexec)
else()
  message(STATUS "rendeq: MPI support off")
endif()

# The report's page (src/cli/report_template.html) compiled in as a string: no file looked up at run time.
set(RENDEQ_REPORT_TEMPLATE_CPP ${CMAKE_BINARY_DIR}/generated/report_template.cpp)
add_custom_command(OUTPUT ${RENDEQ_REPORT_TEMPLATE_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/src/cli/report_template.html
          -DOUT=${RENDEQ_REPORT_TEMPLATE_CPP} -DNAME=kReportTemplate -P ${PROJECT_SOURCE_DIR}/src/cli/embed_text.cmake
  DEPENDS src/cli/report_template.html src/cli/embed_text.cmake VERBATIM)
add_executable(rendeq ${RENDEQ_CLI_SOURCES} ${RENDEQ_REPORT_TEMPLATE_CPP})
target_include_directories(rendeq PRIVATE src)
# An installed rendeq finds its data (the plot scripts) at RENDEQ_DATA_FROM_BIN from its own directory;
# the rendeq in RENDEQ_BUILD_DIR, in the sources (src/cli/common.cpp, data_dir).
include(GNUInstallDirs)
file(RELATIVE_PATH RENDEQ_DATA_FROM_BIN "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_DATADIR}/rendeq")
target_compile_definitions(rendeq PRIVATE RENDEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RENDEQ_BUILD_DIR="$<TARGET_FILE_DIR:rendeq>" RENDEQ_DATA_FROM_BIN="${RENDEQ_DATA_FROM_BIN}")
target_link_libraries(rendeq PRIVATE rendeq_lib)
# cmake --install B --prefix P: P/bin/rendeq and its data, P/share/rendeq/scripts (docs/python.md, "Installing").
install(TARGETS rendeq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(FILES scripts/plot_convergence.py scripts/plot_ladder.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/rendeq/scripts COMPONENT cli)
# The probe of scripts/bench.py mesh (docs/speed.md, "Big meshes"): tinyobjloader + Embree alone, built on
# request (cmake --build B --target mesh_probe), never installed.
add_executable(mesh_probe EXCLUDE_FROM_ALL bench/mesh_probe.cpp)
target_link_libraries(mesh_probe PRIVATE embree tinyobjloader::tinyobjloader)
# The BRDF cost benchmark (docs/speed.md, "BRDF cost"), Google Benchmark, built on request
# (cmake --build B --target bsdf_bench).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bsdf_bench EXCLUDE_FROM_ALL bench/bsdf_bench.cpp)
  target_link_libraries(bsdf_bench PRIVATE rendeq_lib benchmark::benchmark)
endif()
# The mip-mapping study (docs/textures.md, "Mip-mapping"): error and cost of bilinear and trilinear
# lookups on scenes/minified-floor.json, built on request (cmake --build B --target mipmap_study).
add_executable(mipmap_study EXCLUDE_FROM_ALL bench/mipmap_study.cpp)
target_link_libraries(mipmap_study PRIVATE rendeq_lib)
# The probe of scripts/bench.py rays (docs/speed.md, "Ray-rate share"): Embree's raw single-ray traversal
# of the render's own ray mix on its own RTCScene, built on request (cmake --build B --target ray_probe),
# never installed, not a test.
add_executable(ray_probe EXCLUDE_FROM_ALL bench/ray_probe.cpp)
target_link_libraries(ray_probe PRIVATE rendeq_lib)
# Camera rays as rtcIntersect8 packets against single rays (docs/speed.md, "Camera-ray packets"), built on
# request (cmake --build B --target packet_probe), never installed, not a test.
add_executable(packet_probe EXCLUDE_FROM_ALL bench/packet_probe.cpp)
target_link_libraries(packet_probe PRIVATE rendeq_lib)
# Packets for the first two bounces' rays (bench/bounce_probe.cpp), on request as packet_probe.
add_executable(bounce_probe EXCLUDE_FROM_ALL bench/bounce_probe.cpp)
target_link_libraries(bounce_probe PRIVATE rendeq_lib)

include(CTest)
# The Python module `rendeq` (pybind11, for Debian's /usr/bin/python3; docs/python.md). Not in the
# sanitizer and fuzz builds (an instrumented module cannot be loaded by an uninstrumented python3).
option(RENDEQ_PYTHON "Build the Python module when pybind11 is found" ON)
if(RENDEQ_PYTHON AND NOT RENDEQ_SANITIZE AND NOT RENDEQ_FUZZ)
  add_subdirectory(src/python)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(RENDEQ_FUZZ)
  add_subdirectory(fuzz)
endif()
