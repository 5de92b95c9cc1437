lnss_add_module(core SOURCES error.cpp)
