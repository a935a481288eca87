# SPDX-License-Identifier: BSD-3-Clause
# The installed package as another project sees it: a runtime-only build of this tree installed
# into a temporary prefix, examples/ built out of tree against that prefix alone (find_package
# and pkg-config), static and shared.
add_test(NAME package_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:tablegen> $<TARGET_FILE:tableaudit> ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER}
          ${PROJECT_VERSION})
set_tests_properties(package_test PROPERTIES LABELS package TIMEOUT 600)
# The whole toolkit installed as users install it (cmake --install into a temporary prefix, and
# pip install into a venv), then used from outside the tree: tools, tables, the Python package.
if(TARGET isoplane_python)
  add_test(NAME install_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
            ${ISOPLANE_PYTHON} ${PROJECT_SOURCE_DIR}/../shared/data/engine/engine.nhdr)
  set_tests_properties(install_test PROPERTIES LABELS package TIMEOUT 2400 SKIP_RETURN_CODE 77)
endif()
