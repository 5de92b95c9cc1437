# fuzz_oem: arbitrary bytes into the CCSDS OEM (KVN) reader; what parses is turned into
# trajectories, interpolated and written back. Seeds: fuzz/seeds/oem/.
lnss_add_fuzzer(oem SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_oem.cpp LINKS lnss::orbit)
# fuzz_oem_xml: the XML form (libxml2, then the KVN grammar), written back as XML. Seeds:
# fuzz/seeds/oem_xml/.
lnss_add_fuzzer(oem_xml SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_oem_xml.cpp LINKS lnss::orbit)
