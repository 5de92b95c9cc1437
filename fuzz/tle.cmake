# fuzz_tle: arbitrary bytes into the TLE reader, and what parses into SGP4/SDP4.
# The two sources are compiled into the fuzzer itself (instead of linking lnss::gnss) so that
# ASan/UBSan and the coverage instrumentation see the parser and the propagator.
lnss_add_fuzzer(tle
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_tle.cpp
          ${PROJECT_SOURCE_DIR}/src/gnss/tle.cpp
          ${PROJECT_SOURCE_DIR}/src/gnss/sgp4.cpp
  LINKS lnss::time)
target_include_directories(fuzz_tle PRIVATE ${PROJECT_SOURCE_DIR}/src/gnss/include)
