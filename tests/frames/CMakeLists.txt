lnss_add_test(frames SOURCES test_frames.cpp LINKS lnss::frames lnss::ephem)
