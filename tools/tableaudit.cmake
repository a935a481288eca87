add_executable(tableaudit ${CMAKE_CURRENT_LIST_DIR}/tableaudit.cpp)
target_link_libraries(tableaudit PRIVATE isoplane_tablegen isoplane_cli)
