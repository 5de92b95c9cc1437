lnss_add_module(time SOURCES epoch.cpp duration.cpp time_scales.cpp utc_labels.cpp LINKS lnss::core PRIVATE_LINKS PkgConfig::ERFA)
