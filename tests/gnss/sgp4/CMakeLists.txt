# TLE reader and SGP4/SDP4 propagator, validated against python-sgp4 (tests/data/sgp4).
lnss_add_test(gnss_sgp4 SOURCES test_sgp4.cpp test_tle.cpp LINKS lnss::gnss)
