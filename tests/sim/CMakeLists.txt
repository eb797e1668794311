if(TARGET dodge_sim)
  dodge_add_catch_test(NAME test_sim_renderer
    SOURCES test_depth_renderer.cpp test_depth_noise.cpp test_render_reference.cpp
            test_pixel_random.cpp
    LIBS dodge_sim
    LABELS unit property)
endif()
