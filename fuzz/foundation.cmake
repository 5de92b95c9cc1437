# Fuzz targets of the foundation's own parsers: ISO 8601 epochs, scene files, the GPS
# satellite catalogue.
lnss_add_fuzzer(epoch SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_epoch.cpp LINKS lnss::time)
lnss_add_fuzzer(scene SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_scene.cpp LINKS lnss::scene)
lnss_add_fuzzer(satellite_catalog SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_satellite_catalog.cpp LINKS lnss::gnss)
