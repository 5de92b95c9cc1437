# GPS orbit sources: almanacs (YUMA/SEM), broadcast ephemerides (RINEX) and SP3 tables.
# unit: needs only tests/data/almanac and in-test synthetic files (< 1 s each).
lnss_add_test(gnss_orbits SOURCES test_almanac.cpp test_formats.cpp test_gps_block.cpp LINKS lnss::gnss)
# validation: real files from ../shared/reference (skipped when the directory is absent).
if(LNSS_VALIDATION_TESTS)
  lnss_add_test(gnss_orbits_validation SOURCES test_orbits_validation.cpp LINKS lnss::gnss
                LABELS validation)
endif()
