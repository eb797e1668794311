# Defines the imported target dodge::yaml_cpp for the host and the aarch64 cross build.
# Debian 12's libyaml-cpp-dev is not co-installable for two architectures (it is not
# Multi-Arch: same), so a machine set up for the Jetson cross build has the arm64 -dev package
# (headers, cmake config, static library) and, for the host, only the amd64 runtime library
# libyaml-cpp.so.0.7. Use the package's config where it matches the target architecture, else
# the runtime library with the (architecture-independent) headers.
if(TARGET dodge::yaml_cpp)
  return()
endif()
# Static executables (the Jetson build): the package config names libyaml-cpp.so, which a static
# link refuses; find_library below then picks libyaml-cpp.a (.a is the only suffix searched there).
if(NOT DODGE_STATIC_EXECUTABLES)
  find_package(yaml-cpp 0.6 CONFIG QUIET)
endif()
if(yaml-cpp_FOUND AND TARGET yaml-cpp)
  add_library(dodge::yaml_cpp INTERFACE IMPORTED GLOBAL)
  target_link_libraries(dodge::yaml_cpp INTERFACE yaml-cpp)
  # yaml-cpp 0.7's config names the include directory in a variable, not on the target.
  if(YAML_CPP_INCLUDE_DIR)
    target_include_directories(dodge::yaml_cpp INTERFACE ${YAML_CPP_INCLUDE_DIR})
  endif()
  return()
endif()
find_path(DODGE_YAML_CPP_INCLUDE_DIR yaml-cpp/yaml.h)
find_library(DODGE_YAML_CPP_LIBRARY NAMES yaml-cpp libyaml-cpp.so.0.7 libyaml-cpp.so.0.8)
# (with DODGE_STATIC_EXECUTABLES only "yaml-cpp" -> libyaml-cpp.a can match)
if(NOT DODGE_YAML_CPP_INCLUDE_DIR OR NOT DODGE_YAML_CPP_LIBRARY)
  message(FATAL_ERROR "yaml-cpp not found (headers: '${DODGE_YAML_CPP_INCLUDE_DIR}', "
                      "library: '${DODGE_YAML_CPP_LIBRARY}'); run scripts/setup")
endif()
message(STATUS "yaml-cpp: ${DODGE_YAML_CPP_LIBRARY} with headers in ${DODGE_YAML_CPP_INCLUDE_DIR}")
add_library(dodge::yaml_cpp UNKNOWN IMPORTED GLOBAL)
set_target_properties(dodge::yaml_cpp PROPERTIES
  IMPORTED_LOCATION ${DODGE_YAML_CPP_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${DODGE_YAML_CPP_INCLUDE_DIR})
