# The built-in block models are the project's files scenes/antennas/gps_l1_blocks.toml and
# galileo_e1_blocks.toml, compiled in so that a scene without [gps_antennas] needs no path at run time.
set(_incs)
foreach(_pair "gps_l1_blocks;kGpsL1BlocksToml" "galileo_e1_blocks;kGalileoE1BlocksToml")
  list(GET _pair 0 _file)
  list(GET _pair 1 _name)
  set(_in ${PROJECT_SOURCE_DIR}/scenes/antennas/${_file}.toml)
  set(_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/${_file}.inc)
  add_custom_command(OUTPUT ${_inc}
    COMMAND ${CMAKE_COMMAND} -DIN=${_in} -DOUT=${_inc} -DNAME=${_name} -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${_in} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
  list(APPEND _incs ${_inc})
endforeach()
lnss_add_module(link SOURCES antenna.cpp link_budget.cpp ${_incs}
                LINKS lnss::core lnss::gnss Eigen3::Eigen PRIVATE_LINKS tomlplusplus::tomlplusplus TBB::tbb)
target_include_directories(lnss_link PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
