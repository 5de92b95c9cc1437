lnss_add_test(cli SOURCES test_cli.cpp LINKS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
add_dependencies(test_cli lnss)
