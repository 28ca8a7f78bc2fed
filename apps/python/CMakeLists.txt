# The Python module `mixlab` (pybind11, docs/python.md): mixlab/__init__.py, the Python face
# (keyword arguments, numpy arrays), over mixlab/_mixlab, the compiled part, which calls the same
# command code as the program (apps/documents.h). Built into <build>/python/mixlab, so that
# PYTHONPATH=<build>/python imports it; installed under ${MIXLAB_PYTHON_INSTALL_DIR}.
set(MIXLAB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "where cmake --install puts the Python module (a folder on the interpreter's sys.path)")

# NO_EXTRAS: no link-time optimisation or stripping (a 2-core build links it in seconds).
pybind11_add_module(mixlab_python MODULE NO_EXTRAS module.cpp)
target_link_libraries(mixlab_python PRIVATE mixlab_commands mixlab_warnings)
set(python_dir ${CMAKE_BINARY_DIR}/python/mixlab)
set_target_properties(mixlab_python PROPERTIES OUTPUT_NAME _mixlab LIBRARY_OUTPUT_DIRECTORY ${python_dir})
configure_file(mixlab/__init__.py ${python_dir}/__init__.py COPYONLY)
install(TARGETS mixlab_python LIBRARY DESTINATION ${MIXLAB_PYTHON_INSTALL_DIR}/mixlab)
install(FILES mixlab/__init__.py DESTINATION ${MIXLAB_PYTHON_INSTALL_DIR}/mixlab)
