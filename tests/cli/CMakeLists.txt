# End-to-end tests of the `lnss` binary: every subcommand as a user runs it (exit codes,
# messages, the files written, the DESIGN.md contract).
function(lnss_add_cli_test name source)
  lnss_add_test(${name} SOURCES ${source} LINKS nlohmann_json::nlohmann_json ${ARGN})
  target_compile_definitions(test_${name} PRIVATE LNSS_CLI="$<TARGET_FILE:lnss>")
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(test_${name} lnss)
endfunction()

lnss_add_cli_test(cli test_cli.cpp lnss::orbit)
lnss_add_cli_test(cli_replay test_replay.cpp LABELS validation)
lnss_add_cli_test(visibility_cli test_visibility_cli.cpp)
lnss_add_cli_test(cli_filter test_cli_filter.cpp)
# `lnss render`: the pictures, their lines of sight and their refusals.
lnss_add_cli_test(render_cli test_render_cli.cpp)
# `lnss study` (short spans): MPI vs serial, resume, failures, and the report opened in
# headless Chromium.
lnss_add_cli_test(study_cli test_study_cli.cpp)
# `lnss proper-time`: the relativistic proper time of the LNSS clocks.
lnss_add_cli_test(proper_time_cli test_proper_time_cli.cpp)
# `lnss navigate`: orbit determination from Earth-GNSS.
lnss_add_cli_test(navigate_cli test_navigate_cli.cpp lnss::orbit)
# `lnss coverage`: lunar-surface users.
lnss_add_cli_test(coverage_cli test_coverage_cli.cpp lnss::render)
# `lnss export`: the CZML against the pipeline and the CZML schema's shape, and the offline viewer
# in headless Chromium (skips without chromium or the npm CesiumJS build).
lnss_add_cli_test(export_cli test_export_cli.cpp lnss::czml lnss::render)
