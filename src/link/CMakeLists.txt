# The built-in GPS block model is the project's file scenes/antennas/gps_l1_blocks.toml,
# compiled in so that a scene without [link] needs no path at run time.
set(_blocks ${PROJECT_SOURCE_DIR}/scenes/antennas/gps_l1_blocks.toml)
set(_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/gps_l1_blocks.inc)
add_custom_command(OUTPUT ${_inc}
  COMMAND ${CMAKE_COMMAND} -DIN=${_blocks} -DOUT=${_inc} -DNAME=kGpsL1BlocksToml -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${_blocks} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
lnss_add_module(link SOURCES antenna.cpp attitude.cpp link_budget.cpp ${_inc}
                LINKS lnss::core lnss::gnss Eigen3::Eigen PRIVATE_LINKS tomlplusplus::tomlplusplus)
target_include_directories(lnss_link PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
