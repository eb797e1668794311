if(TARGET dodge_sim)
  dodge_add_catch_test(NAME test_map
    SOURCES test_static_map.cpp test_static_map_scene.cpp test_route_planner.cpp test_free_space.cpp
      test_column_pass.cpp
    LIBS dodge_sim
    LABELS unit)
endif()
