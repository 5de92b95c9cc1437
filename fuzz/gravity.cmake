# fuzz_gravity: arbitrary bytes into the .cof / .gfc / .grv gravity-field readers (byte 0 picks
# the reader). Seeds: fuzz/seeds/gravity (excerpts of LP165P.cof, the built-in GL0660B .gfc and
# GL0660B_deg80.grv).
lnss_add_fuzzer(gravity SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_gravity.cpp LINKS lnss::orbit)
