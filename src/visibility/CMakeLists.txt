lnss_add_module(visibility SOURCES interval_set.cpp visibility.cpp line_lanes.cpp timeline_stages.cpp output.cpp records.cpp hdf5_output.cpp
                LINKS lnss::gnss lnss::ephem lnss::frames lnss::orbit lnss::shapes lnss::link lnss::timing lnss::relativity
                      nlohmann_json::nlohmann_json
                PRIVATE_LINKS TBB::tbb)
# HDF5 (Debian libhdf5-dev, the serial C library) for the columnar output (hdf5_output.cpp).
target_include_directories(lnss_visibility PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(lnss_visibility PRIVATE ${HDF5_C_LIBRARIES})
# The line kernel's lanes round as its single lines do only if no compiler fuses a product into a
# sum (line_lanes.cpp: its AVX2 clone has no FMA; this keeps -march builds from fusing either).
target_compile_options(lnss_visibility PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
# The lanes vectorise only when a square root need not set errno and a guarded division may be
# computed in every lane (neither changes a result: no trap handler runs, errno is never read).
set_source_files_properties(line_lanes.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno;-fno-trapping-math>")
