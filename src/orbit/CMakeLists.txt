# Lunar orbits: Kepler elements, force models and the numerical propagator (Boost.Odeint),
# the CR3BP / ephemeris-model NRHO, sampled trajectories and CCSDS OEM.
file(GLOB LNSS_ORBIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lnss_add_module(orbit SOURCES ${LNSS_ORBIT_SOURCES} LINKS lnss::frames lnss::ephem Boost::headers
                PRIVATE_LINKS LibXml2::LibXml2 TBB::tbb)
# GCC 12 reports -W(maybe-)uninitialized inside Boost.Odeint's stepper copy constructors (a
# false positive in boost/numeric/odeint/stepper/explicit_error_generic_rk.hpp, instantiated by
# the files that integrate); silence it there only.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cr3bp.cpp ${CMAKE_CURRENT_SOURCE_DIR}/nrho.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/propagator.cpp
  PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-uninitialized>")
