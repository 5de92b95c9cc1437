lnss_add_test(visibility_intervals SOURCES test_intervals.cpp LINKS lnss::visibility)
lnss_add_test(visibility SOURCES test_visibility.cpp LINKS lnss::visibility lnss::timing)
