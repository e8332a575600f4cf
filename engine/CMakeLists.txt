file(READ ${CMAKE_CURRENT_SOURCE_DIR}/materials/library.json CRATERLAB_LIBRARY_JSON)
configure_file(materials/library_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/library_data.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS materials/library.json)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

add_library(craterlab_engine STATIC
  config_reader.cpp
  scene.cpp
  materials/material_library.cpp
  materials/planar_impact.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/library_data.cpp
  cell_grid.cpp
  rates.cpp
  integrator.cpp
  setup.cpp
  crater_profile.cpp
  diagnostics.cpp
  crater_plan.cpp
  vtk_writer.cpp
  simulation.cpp)
target_include_directories(craterlab_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(craterlab_engine PUBLIC craterlab_analysis Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)

add_executable(crater main.cpp)
target_link_libraries(crater PRIVATE craterlab_engine CLI11::CLI11)
