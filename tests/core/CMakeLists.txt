lnss_add_test(core SOURCES test_interpolation.cpp test_text.cpp test_random.cpp test_fast_atan2.cpp LINKS lnss::core)
