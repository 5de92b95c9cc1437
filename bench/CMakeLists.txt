# Google Benchmark targets. Run with JSON output, e.g.
#   build/bin/bench_foundation --benchmark_format=json --benchmark_out=bench.json
add_executable(bench_foundation bench_foundation.cpp)
target_link_libraries(bench_foundation PRIVATE lnss::pipeline benchmark::benchmark)
target_compile_definitions(bench_foundation PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The lunar force model and numerical propagator on the paper's orbits (+ --altitude-study).
add_executable(bench_orbit bench_orbit.cpp)
target_link_libraries(bench_orbit PRIVATE lnss::pipeline benchmark::benchmark)
target_compile_definitions(bench_orbit PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Lines of sight per second: analytic vs Embree hybrid vs Embree alone, 1/2 threads, 3 Moon meshes.
add_executable(bench_occlusion bench_occlusion.cpp)
target_link_libraries(bench_occlusion PRIVATE lnss::shapes TBB::tbb benchmark::benchmark)
target_include_directories(bench_occlusion PRIVATE ${PROJECT_SOURCE_DIR}/tests/shapes/occlusion)

# A full 61-day visibility timeline per paper orbit, by stage (tables, timeline, outputs).
add_executable(bench_visibility bench_visibility.cpp)
target_link_libraries(bench_visibility PRIVATE lnss::pipeline TBB::tbb benchmark::benchmark)
target_compile_definitions(bench_visibility PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One 61-day timing-filter run (87,840 steps), synthetic 5-10 satellite pattern with outages.
add_executable(bench_timing bench_timing.cpp)
target_link_libraries(bench_timing PRIVATE lnss::timing benchmark::benchmark)

# A 1920x1080 visibility snapshot with a 1.3 M-triangle Moon (target: under 2 s).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE lnss::render benchmark::benchmark)

# The proper time of one clock over 61 days at 60 s: the integrator, and along an ELFO trajectory.
add_executable(bench_relativity bench_relativity.cpp)
target_link_libraries(bench_relativity PRIVATE lnss::pipeline benchmark::benchmark)
target_compile_definitions(bench_relativity PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One 61-day navigation-filter run per paper orbit (issue 16 target: under 5 s).
add_executable(bench_navigation bench_navigation.cpp)
target_link_libraries(bench_navigation PRIVATE lnss::pipeline benchmark::benchmark)
target_compile_definitions(bench_navigation PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The coverage geometry of the south-pole scene's grid over 7 days.
add_executable(bench_coverage bench_coverage.cpp)
target_link_libraries(bench_coverage PRIVATE lnss::pipeline benchmark::benchmark)
target_compile_definitions(bench_coverage PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Orbit-family sweep throughput: lnss study over an [[lnss_family]] of 16 ELFOs (orbits/min).
add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE lnss::study benchmark::benchmark)
target_compile_definitions(bench_sweep PRIVATE LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
