lnss_add_test(core SOURCES test_interpolation.cpp LINKS lnss::core)
