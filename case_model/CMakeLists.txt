# The case model: case files (schema, defaults, validation, resolved and canonical forms) and
# what each module's solvers take from a case. Above analytic/, meshing/ and fem/ (it holds their
# settings structs, header-only), below harness/.
add_library(gearval_case case_file.cpp case_schema.cpp wear_case.cpp)
add_library(gearval::case ALIAS gearval_case)
target_include_directories(gearval_case PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gearval_case
  PUBLIC gearval::analytic gearval::util
  PRIVATE tomlplusplus::tomlplusplus gearval_warnings)
