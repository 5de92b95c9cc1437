lnss_add_module(time SOURCES epoch.cpp duration.cpp LINKS lnss::core PRIVATE_LINKS PkgConfig::ERFA)
