lnss_add_test(ephem SOURCES test_ephemeris.cpp LINKS lnss::ephem)
