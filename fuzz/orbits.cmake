# libFuzzer targets for the GPS orbit readers (almanac, SP3, RINEX navigation).
# Seed corpora: ../shared/reference/gps-almanac and gps-orbits (see tests/data/almanac/README.md).
lnss_add_fuzzer(yuma SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_yuma.cpp LINKS lnss::gnss)
lnss_add_fuzzer(sem SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_sem.cpp LINKS lnss::gnss)
lnss_add_fuzzer(sp3 SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_sp3.cpp LINKS lnss::gnss)
lnss_add_fuzzer(rinex SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_rinex.cpp LINKS lnss::gnss)
