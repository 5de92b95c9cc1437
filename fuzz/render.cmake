# fuzz_png: arbitrary bytes as a PNG (libpng) and as a JPEG/PNG texture map (stb_image).
# Seeds: fuzz/seeds/png/.
lnss_add_fuzzer(png SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_png.cpp LINKS lnss::render)
