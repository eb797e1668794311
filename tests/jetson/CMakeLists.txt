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
dodge_add_catch_test(NAME test_executive
  SOURCES test_executive.cpp
  LIBS dodge_onboard dodge_fake_bebop
  TIMEOUT 120)
