# Defines dodge::opencv: the three OpenCV modules the harness uses (core, imgproc, imgcodecs).
# Why not find_package(OpenCV): Debian ships OpenCV's cmake config only in libopencv-dev, the
# metapackage that pulls in every module (contrib, dnn, viz with VTK, Qt, ffmpeg: ~180 more
# packages and ~120 MB more to download on a fresh machine). scripts/setup installs just the
# three -dev packages, and their headers and libraries are found directly.
if(TARGET dodge::opencv)
  return()
endif()
find_path(DODGE_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(dodge_opencv_libraries)
foreach(module core imgproc imgcodecs)
  find_library(DODGE_OPENCV_${module}_LIBRARY NAMES opencv_${module})
  if(NOT DODGE_OPENCV_${module}_LIBRARY)
    message(FATAL_ERROR "OpenCV module ${module} not found (libopencv-${module}-dev); run scripts/setup")
  endif()
  list(APPEND dodge_opencv_libraries ${DODGE_OPENCV_${module}_LIBRARY})
endforeach()
if(NOT DODGE_OPENCV_INCLUDE_DIR)
  message(FATAL_ERROR "OpenCV headers (opencv2/core.hpp) not found; run scripts/setup")
endif()
add_library(dodge::opencv INTERFACE IMPORTED GLOBAL)
target_include_directories(dodge::opencv SYSTEM INTERFACE ${DODGE_OPENCV_INCLUDE_DIR})
target_link_libraries(dodge::opencv INTERFACE ${dodge_opencv_libraries})
