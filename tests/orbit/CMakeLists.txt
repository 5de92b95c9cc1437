lnss_add_test(orbit SOURCES test_kepler.cpp LINKS lnss::orbit)
