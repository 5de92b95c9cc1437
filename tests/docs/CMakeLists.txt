# The documents: the study tables in README.md and docs/ must be what scripts/docs_tables.py
# generates from the committed reference results (tests/data/study/paper_results.json), and
# every relative link between them must resolve. A second test checks that the check really
# fails on a doctored copy (a changed number, a broken link).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/docs: no Python 3 interpreter, the documents are not checked")
  return()
endif()
add_test(NAME docs_tables
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/docs_tables.py --check
                 --results tests/data/study/paper_results.json --root ${PROJECT_SOURCE_DIR})
add_test(NAME docs_tables_detects_edits
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docs_tables.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_tables docs_tables_detects_edits PROPERTIES LABELS unit)
