# SPDX-License-Identifier: BSD-3-Clause
# The benchmarks' own arithmetic and the machine figures' program, on made-up figures and a small
# buffer: no renderer run, no VTK.
if(TARGET memory_bench)
  add_test(NAME bench_cost_model_test
    COMMAND ${ISOPLANE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cost_model_test.py $<TARGET_FILE:memory_bench>
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench_cost_model_test PROPERTIES TIMEOUT 120 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
