# cmake -DGENERATOR=<exe> -DCOMMITTED=<file> -DOUTPUT=<file> -DREGENERATE=<command text> -P ...
# Runs the generator and fails when its output differs from the committed file.
execute_process(COMMAND ${GENERATOR} OUTPUT_FILE ${OUTPUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${COMMITTED} ${OUTPUT} RESULT_VARIABLE differs)
if(differs)
  message(FATAL_ERROR "${COMMITTED} is not what the tables give (generated: ${OUTPUT}); "
                      "regenerate it with: ${REGENERATE}")
endif()
