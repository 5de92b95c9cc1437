lnss_add_test(ephem SOURCES test_ephemeris.cpp test_body_state_table.cpp LINKS lnss::ephem)
