# SPDX-License-Identifier: BSD-3-Clause
# The source tree's shape: #include lines point down the layers of README.md (check_layers.py
# names each include that breaks a rule), no function body is longer than 80 lines
# (check_function_length.py names each one), and each checker fails on made-up broken trees.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME structure_layers_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_layers_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test)
add_test(NAME structure_function_length_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_function_length_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length.py --self-test)
# No shell pipeline of the tree's scripts can die of SIGPIPE under pipefail (check_pipelines.py).
add_test(NAME structure_pipelines_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_pipelines.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_pipelines_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_pipelines.py --self-test)
# The C API's enums are the C++ enums' twins (check_c_enums.py names an enumerator without its
# twin, of another value, or not tied by a static_assert in runtime/isoplane_c.cpp), the method
# rows match them, and every method, volume format and sample type row appears in the user docs.
add_test(NAME structure_c_enums_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_c_enums.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_c_enums_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_c_enums.py --self-test)
# check_spdx.py names every source file without its SPDX line; its self-test runs on made-up trees.
add_test(NAME structure_spdx_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_spdx.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_spdx_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_spdx.py --self-test)
# Nothing outside tests/ includes a file of tests/ (check_test_includes.py names each include).
add_test(NAME structure_test_includes_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_includes.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_test_includes_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_includes.py --self-test)
# Every tests/<dir>/<name>_test.{cpp,py} names the source or folder it tests (check_test_mirror.py).
add_test(NAME structure_test_mirror_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_mirror.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_test_mirror_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_mirror.py --self-test)
# No source file over 600 lines, no class over 300 (check_file_size.py).
add_test(NAME structure_file_size_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_file_size.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_file_size_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_file_size.py --self-test)
# Every docs/ path the tree cites, and every relative link of a Markdown file, names a file that
# exists (check_doc_links.py).
add_test(NAME structure_doc_links_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_doc_links_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_links.py --self-test)
