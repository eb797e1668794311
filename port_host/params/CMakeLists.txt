# dodge_params: strict YAML reading and writing of the parameter structs and the shared YAML
# reader the scenario files use. No OpenCV: the Jetson port reads the same files through it.
include(cmake/yaml_cpp.cmake)
add_library(dodge_params STATIC
  dodge/params/yaml_reader.cpp
  dodge/params/param_text.cpp
  dodge/params/table_doc.cpp
)
# The parameters file covers PipelineParams, which exists once core/dodge/pipeline has landed.
if(EXISTS ${PROJECT_SOURCE_DIR}/core/dodge/pipeline/CMakeLists.txt)
  target_sources(dodge_params PRIVATE dodge/params/pipeline_params_yaml.cpp)
  set(DODGE_HAVE_PIPELINE ON CACHE INTERNAL "core/dodge/pipeline is part of dodge_core")
else()
  set(DODGE_HAVE_PIPELINE OFF CACHE INTERNAL "core/dodge/pipeline is part of dodge_core")
endif()
target_include_directories(dodge_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_params PUBLIC dodge::core dodge::yaml_cpp)
target_compile_options(dodge_params PRIVATE -Wall -Wextra -Wpedantic -Werror)

# dodge-params-doc prints docs/parameters.md from the parameter tables (tests/docs checks it).
if(DODGE_HAVE_PIPELINE)
  add_executable(dodge-params-doc tools/dodge_params_doc.cpp)
  target_link_libraries(dodge-params-doc PRIVATE dodge_params)
  target_compile_options(dodge-params-doc PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
