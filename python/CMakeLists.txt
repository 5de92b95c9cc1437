# The `lnss` Python package: a pure-Python front (python/lnss/) over the compiled _lnss module
# (python/src/), both assembled in ${PROJECT_BINARY_DIR}/python/lnss, which is what the system
# Python imports (scripts/setup.sh puts a .pth file pointing at ${PROJECT_BINARY_DIR}/python
# into its site-packages; docs/python.md).
# NO_EXTRAS: no LTO or strip (the static libraries it links are not LTO objects anyway).
pybind11_add_module(_lnss MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_lnss PRIVATE lnss::pipeline lnss::study lnss::render)
target_compile_definitions(_lnss PRIVATE LNSS_VERSION="${PROJECT_VERSION}")
target_compile_options(_lnss PRIVATE ${LNSS_WARNINGS})
set(LNSS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set_target_properties(_lnss PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LNSS_PYTHON_DIR}/lnss)

# The pure-Python files, copied next to the extension whenever they change.
set(py_files __init__.py __init__.pyi py.typed)
set(py_outputs "")
foreach(f ${py_files})
  add_custom_command(OUTPUT ${LNSS_PYTHON_DIR}/lnss/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/lnss/${f} ${LNSS_PYTHON_DIR}/lnss/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lnss/${f})
  list(APPEND py_outputs ${LNSS_PYTHON_DIR}/lnss/${f})
endforeach()
add_custom_target(lnss_python_files ALL DEPENDS ${py_outputs})
add_dependencies(_lnss lnss_python_files)
