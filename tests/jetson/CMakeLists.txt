# port_jetson suites. The socket tests use 127.0.0.1 only and stop by themselves.
dodge_add_catch_test(NAME test_bebop_codec
  SOURCES test_bebop_codec.cpp
  LIBS dodge_bebop)
dodge_add_catch_test(NAME test_bebop_link
  SOURCES test_bebop_link.cpp
  LIBS dodge_fake_bebop
  LABELS unit slow
  TIMEOUT 120)
if(CMAKE_CROSSCOMPILING)
  foreach(label unit slow)
    set_property(TEST test_bebop_link.${label} APPEND PROPERTY ENVIRONMENT DODGE_UNDER_EMULATOR=1)
  endforeach()
endif()
dodge_add_catch_test(NAME test_safety_policy
  SOURCES test_safety_policy.cpp
  LIBS dodge_onboard)
dodge_add_catch_test(NAME test_onboard_inputs
  SOURCES test_onboard_inputs.cpp
  LIBS dodge_onboard dodge_fake_bebop)
dodge_add_catch_test(NAME test_onboard_config
  SOURCES test_onboard_config.cpp
  LIBS dodge_onboard_config)
# port_jetson/README.md's table of the onboard keys is generated from config/onboard_params.def.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME jetson.readme_onboard_keys_current
    COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:dodge-onboard-params-doc>
      -DREADME=${PROJECT_SOURCE_DIR}/port_jetson/README.md
      -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/onboard_keys.md
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_readme_section.cmake)
  set_tests_properties(jetson.readme_onboard_keys_current PROPERTIES LABELS unit TIMEOUT 60)
endif()
if(TARGET dodge_onboard_pipeline)
  dodge_add_catch_test(NAME test_pipeline_planner
    SOURCES test_pipeline_planner.cpp
    LIBS dodge_onboard_pipeline)
endif()
dodge_add_catch_test(NAME test_executive
  SOURCES test_executive.cpp
  LIBS dodge_onboard dodge_fake_bebop
  TIMEOUT 120)

# libFuzzer runs of the frame decoder and the discovery reply parser (label fuzz), 15 s each
# (DODGE_FUZZ_SECONDS; a longer campaign: port_jetson/fuzz/run_fuzzer.sh run DIR NAME 3600),
# in the host Release build only: they need clang-14 with libFuzzer, and under ASan or qemu they
# would repeat the same work slower.
find_program(DODGE_CLANG14 clang++-14)
if(DODGE_CLANG14 AND NOT CMAKE_CROSSCOMPILING AND NOT DODGE_SANITIZE)
  set(DODGE_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz test runs in ctest")
  set(fuzz_dir ${CMAKE_BINARY_DIR}/port_jetson/fuzz)
  add_test(NAME fuzz_build COMMAND ${PROJECT_SOURCE_DIR}/port_jetson/fuzz/run_fuzzer.sh build ${fuzz_dir})
  set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP dodge_fuzz TIMEOUT 300)
  foreach(name fuzz_frames fuzz_discovery)
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/port_jetson/fuzz/run_fuzzer.sh run ${fuzz_dir} ${name} ${DODGE_FUZZ_SECONDS})
    set_tests_properties(${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED dodge_fuzz TIMEOUT 120)
  endforeach()
endif()

# dodge-onboard --dry-run end to end (needs the pipeline and the replay layout's reader).
# Host builds only: the script starts the programs directly, not through the cross build's
# qemu emulator (the executive itself is tested under qemu by test_executive).
if(TARGET dodge-onboard AND TARGET dodge-log-export AND TARGET dodge_port_host AND NOT CMAKE_CROSSCOMPILING)
  add_executable(make_test_sequence make_test_sequence.cpp)
  target_link_libraries(make_test_sequence PRIVATE dodge_port_host)
  add_executable(check_commands_clear check_commands_clear.cpp)
  target_link_libraries(check_commands_clear PRIVATE dodge_port_host dodge::core)
  add_test(NAME dodge_onboard_dry_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dry_run_test.sh $<TARGET_FILE_DIR:dodge-onboard>
                   ${CMAKE_CURRENT_BINARY_DIR}/dry_run)
  set_tests_properties(dodge_onboard_dry_run PROPERTIES LABELS unit TIMEOUT 120)
  # The same with the static map on a partition sequence that dodge-sim renders in the test.
  if(TARGET dodge-sim)
    add_test(NAME dodge_onboard_dry_run_partition
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dry_run_partition_test.sh $<TARGET_FILE_DIR:dodge-onboard>
                     $<TARGET_FILE:dodge-sim> ${PROJECT_SOURCE_DIR}/harness/scenarios
                     ${CMAKE_CURRENT_BINARY_DIR}/dry_run_partition)
    set_tests_properties(dodge_onboard_dry_run_partition PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  # The script finds every program in one directory.
  set_target_properties(make_test_sequence check_commands_clear dodge-onboard dodge-fake-bebop dodge-log-export
                        PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
