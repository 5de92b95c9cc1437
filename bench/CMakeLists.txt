# Google Benchmark targets. Run with JSON output, e.g.
#   build/bin/bench_foundation --benchmark_format=json --benchmark_out=bench.json
add_executable(bench_foundation bench_foundation.cpp)
target_link_libraries(bench_foundation PRIVATE lnss::context benchmark::benchmark)
target_compile_definitions(bench_foundation PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The lunar force model and numerical propagator on the paper's orbits (+ --altitude-study).
add_executable(bench_orbit bench_orbit.cpp)
target_link_libraries(bench_orbit PRIVATE lnss::context benchmark::benchmark)
target_compile_definitions(bench_orbit PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
