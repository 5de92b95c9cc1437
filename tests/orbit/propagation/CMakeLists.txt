# Lunar gravity field, lunar force model and the numerical propagator (issue 3, items 2-3).
lnss_add_test(orbit_propagation
  SOURCES test_gravity_field.cpp test_gravity_readers.cpp test_lunar_force_model.cpp test_propagator.cpp test_multistep.cpp
  LINKS lnss::orbit)
# Reads ../shared/reference/gravity (LP165P.cof, GL0660B_deg80.grv); skips when absent.
lnss_add_test(orbit_propagation_validation
  SOURCES test_gravity_reference.cpp
  LINKS lnss::orbit LABELS validation)
