# Golden-output regression (README.md here): the CSV differ, the golden run over the committed
# recording, dodge-golden (writes its tables; scripts/update-golden and the two-process test).
add_library(dodge_golden_support STATIC csv_compare.cpp golden_run.cpp)
target_include_directories(dodge_golden_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dodge_golden_support PUBLIC dodge::core dodge_port_host)
target_compile_options(dodge_golden_support PRIVATE -Wall -Wextra -Wpedantic -Werror)

add_executable(dodge-golden dodge_golden.cpp)
target_link_libraries(dodge-golden PRIVATE dodge_golden_support)
target_compile_options(dodge-golden PRIVATE -Wall -Wextra -Werror)
dodge_static_link(dodge-golden)

dodge_add_catch_test(NAME test_golden_support SOURCES test_csv_compare.cpp
  LIBS dodge_golden_support LABELS unit)

# Bit-identical on x86-64 (the expected tables are made there); on other processors (aarch64:
# another libm) within the tolerance that README.md documents.
dodge_add_catch_test(NAME test_golden SOURCES test_golden.cpp
  LIBS dodge_golden_support LABELS golden TIMEOUT 300)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(test_golden PRIVATE DODGE_GOLDEN_EXACT=1)
else()
  target_compile_definitions(test_golden PRIVATE DODGE_GOLDEN_EXACT=0
    DODGE_GOLDEN_ABS_TOL=1e-10 DODGE_GOLDEN_REL_TOL=1e-10)
endif()

# Determinism across processes: dodge-golden twice, then byte-for-byte equal tables.
set(golden_input ${PROJECT_SOURCE_DIR}/tests/golden/data/input)
foreach(run 1 2)
  add_test(NAME golden.process_run${run}
    COMMAND dodge-golden --input ${golden_input} --out ${CMAKE_CURRENT_BINARY_DIR}/process-${run})
  set_tests_properties(golden.process_run${run} PROPERTIES LABELS golden TIMEOUT 300
    FIXTURES_SETUP golden_processes)
endforeach()
add_test(NAME golden.processes_identical
  COMMAND ${CMAKE_COMMAND} -DA=${CMAKE_CURRENT_BINARY_DIR}/process-1
    -DB=${CMAKE_CURRENT_BINARY_DIR}/process-2
    "-DTABLES=frames.csv;detections.csv;tracks.csv;predictions.csv;commands.csv"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_dirs.cmake)
set_tests_properties(golden.processes_identical PROPERTIES LABELS golden
  FIXTURES_REQUIRED golden_processes)
