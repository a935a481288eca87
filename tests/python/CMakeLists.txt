# SPDX-License-Identifier: BSD-3-Clause
# The Python module's tests (pytest from Debian, run by ISOPLANE_PYTHON with the built module on
# PYTHONPATH): they compare the module with the tools, so they need the tools built first.
if(TARGET isoplane_python)
  add_test(NAME python_module_test
    COMMAND ${CMAKE_COMMAND} -E env
      PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
      ISOPLANE_BIN=$<TARGET_FILE_DIR:isorender>
      ISOPLANE_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data
      ISOPLANE_TABLES=${PROJECT_SOURCE_DIR}/tables/generated
      ${ISOPLANE_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_module_test PROPERTIES TIMEOUT 1200)
  if(ISOPLANE_TEST_HOST_ENV)
    set_property(TEST python_module_test APPEND PROPERTY ENVIRONMENT ${ISOPLANE_TEST_HOST_ENV})
  endif()
endif()
