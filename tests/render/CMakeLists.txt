lnss_add_test(render SOURCES test_render.cpp LINKS lnss::render)
