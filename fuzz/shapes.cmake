# fuzz_dem_label: arbitrary bytes as a PDS3 label (parser + DEM layout; small valid layouts are
# meshed). fuzz_mesh_import: arbitrary bytes through assimp (first byte picks the format hint)
# and checkMesh with repair. Seeds: fuzz/seeds/dem_label/, fuzz/seeds/mesh_import/.
lnss_add_fuzzer(dem_label SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_dem_label.cpp LINKS lnss::shapes)
lnss_add_fuzzer(mesh_import SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_mesh_import.cpp LINKS lnss::shapes)
