lnss_add_test(time SOURCES test_epoch.cpp test_time_scales.cpp test_utc_labels.cpp LINKS lnss::time PkgConfig::ERFA)
