target_sources(dodge_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/detector_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/depth_bins.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ground_filter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/u_depth_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/poi_grouping.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/obstacle_box.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/detection_uncertainty.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/world_transform.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/u_depth_detector.cpp
)
