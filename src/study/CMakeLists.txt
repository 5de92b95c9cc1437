lnss_add_module(study SOURCES study.cpp report.cpp
                LINKS lnss::pipeline nlohmann_json::nlohmann_json PRIVATE_LINKS TBB::tbb)
target_compile_definitions(lnss_study PRIVATE LNSS_VERSION="${PROJECT_VERSION}")
