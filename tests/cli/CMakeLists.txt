lnss_add_test(cli SOURCES test_cli.cpp LINKS nlohmann_json::nlohmann_json lnss::orbit)
target_compile_definitions(test_cli PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
add_dependencies(test_cli lnss)

lnss_add_test(cli_replay SOURCES test_replay.cpp LINKS nlohmann_json::nlohmann_json LABELS validation)
target_compile_definitions(test_cli_replay PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
add_dependencies(test_cli_replay lnss)

lnss_add_test(visibility_cli SOURCES test_visibility_cli.cpp LINKS nlohmann_json::nlohmann_json)
target_compile_definitions(test_visibility_cli PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
add_dependencies(test_visibility_cli lnss)

lnss_add_test(cli_filter SOURCES test_cli_filter.cpp LINKS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_filter PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
add_dependencies(test_cli_filter lnss)
