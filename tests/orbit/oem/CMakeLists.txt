# Sampled trajectories (Hermite/Lagrange vs closed-form two-body), CCSDS OEM read/write, and
# lnss Kepler vs the poliastro two-body oracle (tests/data/twobody/README.md).
lnss_add_test(orbit_oem
  SOURCES test_trajectory.cpp test_oem.cpp test_oem_v3_xml.cpp test_twobody_poliastro.cpp
  LINKS lnss::orbit nlohmann_json::nlohmann_json)
