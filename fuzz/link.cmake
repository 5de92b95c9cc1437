# fuzz_antenna_pattern: arbitrary bytes as a pattern file (1-D table or 2-D grid).
# fuzz_gps_antennas: arbitrary bytes as the per-block GPS antenna model (TOML).
# Seeds: fuzz/seeds/antenna_pattern/, fuzz/seeds/gps_antennas/.
lnss_add_fuzzer(antenna_pattern SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_antenna_pattern.cpp LINKS lnss::link)
lnss_add_fuzzer(gps_antennas SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_gps_antennas.cpp LINKS lnss::link)
