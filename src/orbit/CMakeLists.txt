# Lunar orbits: Kepler elements, force models and the numerical propagator (Boost.Odeint),
# the CR3BP / ephemeris-model NRHO, sampled trajectories and CCSDS OEM.
file(GLOB LNSS_ORBIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lnss_add_module(orbit SOURCES ${LNSS_ORBIT_SOURCES} LINKS lnss::frames lnss::ephem Boost::headers)
# GCC 12 reports -Wmaybe-uninitialized inside Boost.Odeint's stepper copy constructors (a known
# false positive in boost/numeric/odeint/stepper/explicit_error_generic_rk.hpp); keep the rest.
target_compile_options(lnss_orbit PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
