# The source tree's shape: #include lines point down the layers of README.md (check_layers.py
# names each include that breaks a rule), and the checker itself fails on made-up broken trees.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME structure_layers_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME structure_layers_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test)
