# One folder per module; LNSS_SKIP_TEST_DIRS (a ;-list) leaves some out of a developer build.
set(LNSS_SKIP_TEST_DIRS "" CACHE STRING "test folders to leave out (developer builds)")
foreach(dir core time frames ephem gnss/sgp4 gnss/orbits gnss/sis link scene orbit orbit/propagation orbit/nrho orbit/oem shapes/meshes shapes/occlusion shapes/terrain relativity visibility pipeline timing navigation coverage study cli render docs python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST LNSS_SKIP_TEST_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
