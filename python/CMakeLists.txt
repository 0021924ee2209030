# The Python package `railopt` (docs/python.md): a pybind11 extension over the
# runner (include/railopt/runner/design/design_evaluator.h, include/railopt/runner/study/study_command.h) and a thin
# pure-Python layer (railopt/__init__.py). Built by the normal build into
# build/python/railopt/ (PYTHONPATH=build/python) and installed beside the
# libraries.
# Python3 and pybind11 are found by the top-level CMakeLists.txt (the tests use
# Python3_EXECUTABLE too).

set(package_dir ${PROJECT_BINARY_DIR}/python/railopt)
pybind11_add_module(railopt_python MODULE railopt_module.cc python_values.cc python_problem.cc)
target_link_libraries(railopt_python PRIVATE railopt_runner railopt_options)
# pybind11's headers are third-party: their warnings are not ours.
target_include_directories(railopt_python SYSTEM PRIVATE ${pybind11_INCLUDE_DIRS})
set_target_properties(railopt_python PROPERTIES
  OUTPUT_NAME _railopt LIBRARY_OUTPUT_DIRECTORY ${package_dir})
configure_file(railopt/__init__.py ${package_dir}/__init__.py COPYONLY)

set(RAILOPT_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the railopt Python package (relative to the prefix)")
install(TARGETS railopt_python LIBRARY DESTINATION ${RAILOPT_PYTHON_INSTALL_DIR}/railopt)
install(FILES railopt/__init__.py DESTINATION ${RAILOPT_PYTHON_INSTALL_DIR}/railopt)
