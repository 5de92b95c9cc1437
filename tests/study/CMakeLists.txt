# `lnss study` end to end on the built binary (short spans): MPI vs serial, resume, failures,
# and the report opened in headless Chromium.
lnss_add_test(study_cli SOURCES test_study_cli.cpp LINKS nlohmann_json::nlohmann_json)
target_compile_definitions(test_study_cli PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
target_include_directories(test_study_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(test_study_cli lnss)

# The study library on the default scene against the committed reference records.
lnss_add_test(study_reference SOURCES test_study_reference.cpp LINKS lnss::study LABELS regression)
