lnss_add_module(visibility SOURCES interval_set.cpp visibility.cpp timeline_stages.cpp output.cpp records.cpp hdf5_output.cpp
                LINKS lnss::gnss lnss::ephem lnss::frames lnss::orbit lnss::shapes lnss::link lnss::timing lnss::relativity
                      nlohmann_json::nlohmann_json
                PRIVATE_LINKS TBB::tbb)
# HDF5 (Debian libhdf5-dev, the serial C library) for the columnar output (hdf5_output.cpp).
target_include_directories(lnss_visibility PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(lnss_visibility PRIVATE ${HDF5_C_LIBRARIES})
