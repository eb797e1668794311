# core/track: association, Kalman filter, life cycle, prediction and selection (issue 4).
target_sources(dodge_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/track.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tracker_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kalman.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/assignment.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/association.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lifecycle.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/manoeuvre.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/field_of_view.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/predictor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/selection.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tracker.cpp
)
