# Helpers that keep every module and test alike (STYLE.md convention 14).

# -Wrestrict: GCC 12 false positives inside std::string.
set(LNSS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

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
endfunction()
