# core/map: the bounded static map of walls, furniture and static tracks (issue 18).
target_sources(dodge_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/static_map_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static_map_insert.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static_map_clear.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/free_space_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/free_space.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/route_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/route_planner.cpp
)
