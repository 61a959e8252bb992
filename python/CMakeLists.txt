# The Python module `armsim` (docs/python.md): the C++ extension _armsim (pybind11) and the
# package around it, assembled in ${PROJECT_BINARY_DIR}/python/armsim — put
# ${PROJECT_BINARY_DIR}/python on PYTHONPATH to import it.
# NO_EXTRAS: no link-time optimisation (a minute of serial LTO for nothing measurable here)
pybind11_add_module(_armsim MODULE NO_EXTRAS src/armsim_module.cc)
target_link_libraries(_armsim PRIVATE armsim::sim)
armsim_warnings(_armsim)
set(ARMSIM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/armsim)
set_target_properties(_armsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARMSIM_PYTHON_PACKAGE_DIR}
                                         CXX_VISIBILITY_PRESET hidden)

# the pure-Python files, copied beside the extension whenever they change
set(armsim_py_sources armsim/__init__.py)
set(armsim_py_outputs)
foreach(f ${armsim_py_sources})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f}
                             ${PROJECT_BINARY_DIR}/python/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND armsim_py_outputs ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(armsim_python ALL DEPENDS ${armsim_py_outputs} _armsim)
