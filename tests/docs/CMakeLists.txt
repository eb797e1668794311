# Every reference in a comment resolves (check_references.py): docs/<file>.md "<section>"
# headings, "erratum N" anchors in docs/design.md, and *.hpp / *.cpp / *.md file names. It reads
# the source tree only, so it runs in every build (host, sanitizer, cross) the same way.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.references
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_references.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.references PROPERTIES LABELS unit TIMEOUT 60)
endif()

# docs/parameters.md is generated from the parameter tables (core/dodge/**/*.def). Checked in
# the host builds: the tables are the same in a cross build, whose generator would need qemu.
if(TARGET dodge-params-doc AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME docs.parameters_current
    COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:dodge-params-doc>
      -DCOMMITTED=${PROJECT_SOURCE_DIR}/docs/parameters.md
      -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/parameters.md
      "-DREGENERATE=$<TARGET_FILE:dodge-params-doc> > docs/parameters.md"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_generated.cmake)
  set_tests_properties(docs.parameters_current PROPERTIES LABELS unit TIMEOUT 60)
endif()
