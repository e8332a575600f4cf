# The engine, in layers (each includes only the ones before it):
#   util -> materials -> sph -> scene -> measure -> io -> run -> cli
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/materials/library.json CRATERLAB_LIBRARY_JSON)
configure_file(materials/library_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/library_data.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS materials/library.json)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

add_library(craterlab_engine STATIC
  util/config_reader.cpp
  util/json_path.cpp
  materials/material_library.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/library_data.cpp
  materials/planar_impact.cpp
  sph/cell_grid.cpp
  sph/rates.cpp
  sph/neighbour_list.cpp
  sph/integrator.cpp
  sph/block_integrator.cpp
  scene/scene.cpp
  scene/scene_read.cpp
  scene/scene_resolve.cpp
  scene/setup.cpp
  scene/crater_prediction.cpp
  scene/crater_plan.cpp
  scene/lattice.cpp
  scene/graded_lattice.cpp
  scene/graded_lattice_3d.cpp
  scene/particle_count.cpp
  measure/crater_profile.cpp
  measure/column_collapse.cpp
  measure/energy_log.cpp
  measure/crater_history.cpp
  measure/seismic_probes.cpp
  measure/peak_acceleration.cpp
  measure/shock_attenuation.cpp
  measure/diagnostics.cpp
  io/atomic_file.cpp
  io/vtk_writer.cpp
  io/checkpoint.cpp
  io/run_result.cpp
  io/result_writer.cpp
  run/simulation.cpp
  run/simulation_result.cpp
  run/simulation_checkpoint.cpp)
target_include_directories(craterlab_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(craterlab_engine PUBLIC craterlab_analysis Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)

add_executable(crater cli/main.cpp cli/run_command.cpp cli/plan_command.cpp cli/sound_speed_command.cpp)
target_link_libraries(crater PRIVATE craterlab_engine CLI11::CLI11)
