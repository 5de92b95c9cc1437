lnss_add_test(shapes_occlusion SOURCES test_occlusion.cpp LINKS lnss::shapes)
