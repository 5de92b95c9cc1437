lnss_add_module(visibility SOURCES interval_set.cpp visibility.cpp output.cpp
                LINKS lnss::context lnss::link lnss::timing nlohmann_json::nlohmann_json PRIVATE_LINKS TBB::tbb)
