if(TARGET dodge_budget_support)
  dodge_add_catch_test(NAME test_bench_support SOURCES test_budget_support.cpp
    LIBS dodge_budget_support LABELS unit)
endif()

# dodge-budget's command line (output directory, bad input), host builds: the script starts the
# program directly, not through the cross build's emulator.
if(TARGET dodge-budget AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME dodge_budget_cli
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/budget_cli_test.sh $<TARGET_FILE:dodge-budget>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/budget_cli)
  set_tests_properties(dodge_budget_cli PROPERTIES LABELS unit TIMEOUT 120)
endif()
