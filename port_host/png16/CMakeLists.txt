# dodge_png16: read and write 16-bit grayscale PNG depth frames with libpng. No OpenCV, so the
# Jetson build (golden tests, the onboard replay source) can use it too.
find_package(PNG REQUIRED)
add_library(dodge_png16 STATIC png16.cpp)
target_include_directories(dodge_png16 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dodge_png16 PUBLIC PNG::PNG)
target_compile_options(dodge_png16 PRIVATE -Wall -Wextra -Werror)
