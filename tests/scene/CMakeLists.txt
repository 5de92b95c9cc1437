lnss_add_test(scene SOURCES test_scene.cpp LINKS lnss::scene)
