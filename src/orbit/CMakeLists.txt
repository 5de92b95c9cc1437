lnss_add_module(orbit SOURCES kepler.cpp LINKS lnss::frames)
