lnss_add_test(visibility_intervals SOURCES test_intervals.cpp LINKS lnss::visibility)
# The timeline stages on an analytic line model (no scene, no mesh).
lnss_add_test(visibility_stages SOURCES test_stages.cpp LINKS lnss::visibility)
