add_library(gearval_meshing
  mesh_model.cpp
  gear_outline.cpp
  gmsh_mesher.cpp
  gear_pair_mesh.cpp
  mesh_io.cpp
  synthetic_wear.cpp)
add_library(gearval::meshing ALIAS gearval_meshing)
target_include_directories(gearval_meshing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gearval_meshing
  PUBLIC gearval::analytic gearval::util
  PRIVATE Gmsh::Gmsh fmt::fmt gearval_warnings)
