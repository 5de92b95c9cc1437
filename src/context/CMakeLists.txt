lnss_add_module(context SOURCES context.cpp
                LINKS lnss::scene lnss::ephem lnss::gnss lnss::orbit lnss::shapes nlohmann_json::nlohmann_json
                PRIVATE_LINKS OpenSSL::Crypto)
target_compile_definitions(lnss_context PRIVATE LNSS_VERSION="${PROJECT_VERSION}")
