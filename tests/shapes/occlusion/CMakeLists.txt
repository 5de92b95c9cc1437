lnss_add_test(shapes_occlusion SOURCES test_occlusion.cpp test_segment_clip.cpp LINKS lnss::shapes)
