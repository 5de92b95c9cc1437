lnss_add_test(render SOURCES test_render.cpp LINKS lnss::render)

lnss_add_test(render_cli SOURCES test_render_cli.cpp LINKS nlohmann_json::nlohmann_json)
target_include_directories(test_render_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_render_cli PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
add_dependencies(test_render_cli lnss)
