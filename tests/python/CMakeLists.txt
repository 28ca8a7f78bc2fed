# The Python module's tests (pytest, test_mixlab.py): the module against the program (MIXLAB_EXE)
# and against the published references the C++ tests cite. One CTest entry runs them all.
add_test(NAME "python: the mixlab module's pytest suite"
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties("python: the mixlab module's pytest suite" PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MIXLAB_EXE=$<TARGET_FILE:mixlab>;PYTHONDONTWRITEBYTECODE=1")
