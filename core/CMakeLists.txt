# dodge_core: the static-allocation, deterministic onboard core. Links nothing but Eigen.
add_library(dodge_core STATIC
  dodge/status.cpp
  dodge/validate.cpp
  dodge/sensor_model.cpp
  dodge/math/erfinv.cpp
  dodge/math/rotation.cpp
)
add_library(dodge::core ALIAS dodge_core)
target_include_directories(dodge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_core PUBLIC Eigen3::Eigen)
target_compile_options(dodge_core PRIVATE
  -Wall -Wextra -Wpedantic -Werror -fno-exceptions -fno-rtti)
# Eigen must never report errors by throwing in core (it does not, with -fno-exceptions).
if(DODGE_PRECOMPILED_HEADERS)
  # Parsing Eigen is ~1 s of each of core's ~40 files, three builds over in scripts/test. The
  # headers are force-included, so a core file that forgets its Eigen include still builds
  # here: the build without (-DDODGE_PRECOMPILED_HEADERS=OFF) is the include check.
  target_precompile_headers(dodge_core PRIVATE
    <Eigen/Core> <Eigen/Geometry> <Eigen/Cholesky> <Eigen/Eigenvalues>)
endif()

# Each component adds its own sources with target_sources(dodge_core PRIVATE ...).
foreach(component detect track map qp plan pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dodge/${component}/CMakeLists.txt)
    add_subdirectory(dodge/${component})
  endif()
endforeach()
