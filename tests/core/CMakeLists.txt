lnss_add_test(core SOURCES test_interpolation.cpp test_text.cpp LINKS lnss::core)
