# The Python package's pytest suite and the examples/python scripts, run by CTest with the
# system Python on the build's package (PYTHONPATH=build/python) and the build's lnss CLI,
# whose outputs the suite compares against. Label "python"; `ctest -R python` runs them all.
if(NOT TARGET _lnss)
  return()
endif()
set(lnss_python_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "LNSS_CLI=$<TARGET_FILE:lnss>"
    "LNSS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg")

add_test(NAME python.pytest
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${lnss_python_env}" LABELS python TIMEOUT 300)

# The examples on short spans (CI); each writes into this build folder.
set(examples ${PROJECT_SOURCE_DIR}/examples/python)
add_test(NAME python.example.paper_visibility_table
         COMMAND ${Python_EXECUTABLE} ${examples}/paper_visibility_table.py --duration-days 2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/paper_visibility_table.json)
add_test(NAME python.example.plot_timeline
         COMMAND ${Python_EXECUTABLE} ${examples}/plot_timeline.py --duration-days 1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/plot_timeline.png)
add_test(NAME python.import_version
         COMMAND ${Python_EXECUTABLE} -c "import lnss; print(lnss.__version__)")
set_tests_properties(python.example.paper_visibility_table python.example.plot_timeline python.import_version
                     PROPERTIES ENVIRONMENT "${lnss_python_env}" LABELS python TIMEOUT 300)
