lnss_add_module(core SOURCES error.cpp atomic_file.cpp read_file.cpp LINKS Eigen3::Eigen)
