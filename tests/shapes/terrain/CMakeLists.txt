# Integration of the shapes engines: the LOLA terrain Moon against the sphere (needs
# ../shared/reference), and the CGAL reference against Embree and the analytic engine.
lnss_add_test(shapes_terrain SOURCES test_terrain.cpp LINKS lnss::shapes LABELS validation)
lnss_add_test(shapes_three_engines SOURCES test_three_engines.cpp LINKS lnss::shapes)
