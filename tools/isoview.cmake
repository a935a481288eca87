# SPDX-License-Identifier: BSD-3-Clause
# isoview: the browser viewer, a cpp-httplib server (Debian's libcpp-httplib-dev) on 127.0.0.1.
# Its page (tools/isoview/page) is compiled in by tools/isoview/embed_page.cmake.
add_library(isoplane_isoview STATIC ${CMAKE_CURRENT_LIST_DIR}/isoview_session.cpp
  ${CMAKE_CURRENT_LIST_DIR}/isoview_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/isoview_frames.cpp ${CMAKE_CURRENT_LIST_DIR}/frame_sequence.cpp)
target_link_libraries(isoplane_isoview PUBLIC isoplane_sequence isoplane_render isoplane_standard_tables isoplane_cli Threads::Threads)
pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
if(HTTPLIB_FOUND)
  set(isoview_page_files ${CMAKE_CURRENT_LIST_DIR}/isoview/page/index.html
    ${CMAKE_CURRENT_LIST_DIR}/isoview/page/isoview.js ${CMAKE_CURRENT_LIST_DIR}/isoview/page/isoview_scene.js
    ${CMAKE_CURRENT_LIST_DIR}/isoview/page/isoview.css)
  string(REPLACE ";" "|" isoview_page_arg "${isoview_page_files}")
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/isoview_page.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/isoview_page.cpp "-DFILES=${isoview_page_arg}"
      -P ${CMAKE_CURRENT_LIST_DIR}/isoview/embed_page.cmake
    DEPENDS ${isoview_page_files} ${CMAKE_CURRENT_LIST_DIR}/isoview/embed_page.cmake
    COMMENT "Embedding isoview's page" VERBATIM)
  add_executable(isoview ${CMAKE_CURRENT_LIST_DIR}/isoview.cpp ${CMAKE_CURRENT_BINARY_DIR}/isoview_page.cpp)
  target_include_directories(isoview PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(isoview PRIVATE isoplane_isoview isoplane_volume isoplane_image isoplane_runtime
    PkgConfig::HTTPLIB)
else()
  message(STATUS "cpp-httplib not found: isoview is not built (scripts/setup.sh installs libcpp-httplib-dev)")
endif()
