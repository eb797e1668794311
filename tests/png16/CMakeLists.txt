if(TARGET dodge_png16)
  dodge_add_catch_test(NAME test_png16 SOURCES test_png16.cpp LIBS dodge_png16 LABELS unit)
endif()
