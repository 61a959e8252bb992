# The Python module's tests (python/, docs/python.md): unittest, run by the interpreter the
# module was built for, against the build's package folder and the armsim binary beside it.
set(armsim_python_env
    PYTHONPATH=${PROJECT_BINARY_DIR}/python
    ARMSIM_BIN=$<TARGET_FILE:armsim>
    ARMSIM_SOURCE=${PROJECT_SOURCE_DIR}
    PYTHONDONTWRITEBYTECODE=1)
add_test(NAME python.module
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_armsim.py -v
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# docs/python.md's worked example: its python blocks run, their output compared with the text
# blocks that follow them
add_test(NAME python.docs_example
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_example_test.py
                 ${PROJECT_SOURCE_DIR}/docs/python.md
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.module python.docs_example PROPERTIES
                     ENVIRONMENT "${armsim_python_env}" SKIP_RETURN_CODE 77 TIMEOUT 300
                     LABELS python)
