lnss_add_test(link SOURCES test_link.cpp LINKS lnss::link)
