# SPDX-License-Identifier: BSD-3-Clause
add_executable(memory_bench ${CMAKE_CURRENT_LIST_DIR}/memory_bench.cpp)
target_include_directories(memory_bench PRIVATE ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(memory_bench PRIVATE Threads::Threads)
