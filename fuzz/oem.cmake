# fuzz_oem: arbitrary bytes into the CCSDS OEM (KVN) reader; what parses is turned into
# trajectories, interpolated and written back. Seeds: fuzz/seeds/oem/.
lnss_add_fuzzer(oem SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_oem.cpp LINKS lnss::orbit)
