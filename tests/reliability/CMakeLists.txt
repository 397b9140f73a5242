# The catalogue of bad inputs (catalogue.txt): each gets its exit code and a one-line error.
add_test(NAME bad_input_catalogue
  COMMAND ${GEARVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_catalogue.py $<TARGET_FILE:gearval> ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/test_work/bad_input_catalogue)
set_tests_properties(bad_input_catalogue PROPERTIES LABELS "unit;requires_ccx" TIMEOUT 600)
