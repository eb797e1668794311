# cmake -DA=DIR -DB=DIR -DTABLES=a.csv;b.csv -P compare_dirs.cmake
# Fails, naming the first table that differs, unless every table is byte-identical in A and B.
foreach(table IN LISTS TABLES)
  foreach(dir IN ITEMS "${A}" "${B}")
    if(NOT EXISTS "${dir}/${table}")
      message(FATAL_ERROR "${dir}/${table}: missing")
    endif()
  endforeach()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${A}/${table}" "${B}/${table}"
    RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "${table}: the two processes wrote different bytes (${A} vs ${B})")
  endif()
endforeach()
message(STATUS "identical: ${TABLES}")
