lnss_add_test(time SOURCES test_epoch.cpp LINKS lnss::time)
