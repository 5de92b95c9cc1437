# CR3BP halo continuation and the ephemeris-model NRHO (issue 3 item 4).
lnss_add_test(orbit_nrho SOURCES test_cr3bp.cpp test_nrho.cpp LINKS lnss::orbit)
# Writes the designed 61-day NRHO as CSV (MoonInertial and EarthMoonRotating) for
# scripts/plot_nrho.sh; not a test.
add_executable(nrho_csv nrho_csv.cpp)
target_link_libraries(nrho_csv PRIVATE lnss::orbit)
