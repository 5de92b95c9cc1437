# fuzz_tle: arbitrary bytes into the TLE reader, and what parses into SGP4/SDP4. (A fuzz build
# instruments every library, see the top-level CMakeLists.txt, so linking lnss::gnss suffices.)
lnss_add_fuzzer(tle SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_tle.cpp LINKS lnss::gnss)
