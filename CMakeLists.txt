cmake_minimum_required(VERSION 3.25)
project(lnss VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Lunar navigation satellite system time transfer from Earth-GPS")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(LNSS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LNSS_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(LNSS_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(LNSS_VALIDATION_TESTS "Register validation tests that need ../shared/reference" ON)
set(LNSS_SANITIZE OFF CACHE STRING
    "Sanitizers for every target, e.g. address,undefined (ON means that); OFF: none (cmake/lnss.cmake)")

# ---- dependencies: all Debian 12 packages (scripts/install-deps.sh) ----------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
pkg_check_modules(SWE REQUIRED IMPORTED_TARGET swe)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)  # OpenMPI: lnss study across ranks

include(cmake/lnss.cmake)
if(LNSS_BUILD_FUZZERS)
  # Instrument the libraries too, so coverage reaches the parsers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
set(LNSS_SHAPES_PRIVATE_LINKS embree CGAL::CGAL assimp::assimp TBB::tbb)
add_subdirectory(shapes)
add_subdirectory(render)
add_subdirectory(cli)

if(LNSS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(LNSS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(LNSS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
