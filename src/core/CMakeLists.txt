lnss_add_module(core SOURCES error.cpp LINKS Eigen3::Eigen)
