# The study library: the default scene against the committed reference records (before/after
# refactors), as a library, not through the binary (end-to-end: tests/cli/test_study_cli.cpp).
lnss_add_test(study_reference SOURCES test_study_reference.cpp LINKS lnss::study LABELS regression)
