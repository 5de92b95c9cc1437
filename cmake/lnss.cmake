# Helpers that keep every module and test alike (STYLE.md convention 14).

# -Wrestrict: GCC 12 false positives inside std::string.
set(LNSS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# LNSS_SANITIZE=address,undefined: every library, test, benchmark and the lnss binary compiled
# and linked with the sanitizers, no recovery (the first finding aborts the process, so the test
# fails). The tests run with LNSS_SANITIZER_ENV (lnss_add_test), which the lnss binary they start
# through popen and mpirun inherits: the leak suppressions in cmake/lsan.supp name third-party
# libraries only. `bash scripts/setup.sh sanitize` is the CI build (Debug at -O1, asserts on).
if(LNSS_SANITIZE)
  if(LNSS_SANITIZE STREQUAL "ON")
    set(LNSS_SANITIZE address,undefined)
  endif()
  if(LNSS_BUILD_FUZZERS)
    message(FATAL_ERROR "LNSS_SANITIZE and LNSS_BUILD_FUZZERS: the fuzz build has its own sanitizers")
  endif()
  message(STATUS "lnss: sanitizers ${LNSS_SANITIZE}")
  add_compile_options(-fsanitize=${LNSS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LNSS_SANITIZE})
  set(asan_options halt_on_error=1:detect_leaks=1:check_initialization_order=1)
  # The processes mpirun starts (OMPI_MCA_mca_base_env_list) unwind malloc stacks slowly:
  # OpenMPI has no frame pointers, so the fast unwinder stops at its first frame, often inside an
  # MCA component that MPI_Finalize has dlclose'd ("unknown module", no library name to suppress
  # by); the slow one reaches libmpi. Not for every process: it deadlocks in Mesa's LLVM JIT.
  set(LNSS_SANITIZER_ENV
      "ASAN_OPTIONS=${asan_options}"
      "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1"
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan.supp:print_suppressions=0"
      "OMPI_MCA_mca_base_env_list=ASAN_OPTIONS=${asan_options}:fast_unwind_on_malloc=0")
endif()

# lnss_add_module(NAME SOURCES ... LINKS ...)
#   One static library per module, target lnss_<name>, alias lnss::<name>. It exposes only its
#   own include/ directory; reaching another module's header needs an explicit (downward) link.
function(lnss_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS;PRIVATE_LINKS" ${ARGN})
  add_library(lnss_${name} STATIC ${ARG_SOURCES})
  add_library(lnss::${name} ALIAS lnss_${name})
  target_include_directories(lnss_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(lnss_${name} PUBLIC ${ARG_LINKS} PRIVATE ${ARG_PRIVATE_LINKS})
  target_compile_options(lnss_${name} PRIVATE ${LNSS_WARNINGS})
  set_target_properties(lnss_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# lnss_add_test(NAME SOURCES ... LINKS ... [LABELS unit|validation|slow])
function(lnss_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS;LABELS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_LINKS} GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LNSS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    LNSS_SHARED_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(test_${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
  if(LNSS_SANITIZER_ENV)
    # gtest_discover_tests' PROPERTIES cannot carry a list (ENVIRONMENT with several variables), so
    # a ctest include file that runs after the discovered tests' file sets it on each of them.
    set(env_file ${CMAKE_CURRENT_BINARY_DIR}/test_${name}_sanitizer_env.cmake)
    file(WRITE ${env_file}
         "if(test_${name}_TESTS)\n"
         "  set_tests_properties(\${test_${name}_TESTS} PROPERTIES ENVIRONMENT [==[${LNSS_SANITIZER_ENV}]==])\n"
         "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${env_file})
  endif()
endfunction()
