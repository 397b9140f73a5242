gearval_add_test(NAME test_fem_unit
  SOURCES test_ccx_output.cpp test_ccx_deck.cpp test_ccx_runner.cpp test_gci.cpp test_contact_setup.cpp
  LIBS gearval::fem LABELS unit)
gearval_add_test(NAME test_fem_selftest
  SOURCES test_selftest.cpp
  LIBS gearval::fem LABELS requires_ccx)
gearval_add_test(NAME test_fem_regression
  SOURCES test_fem_regression.cpp
  LIBS gearval::util LABELS "regression;requires_ccx")
