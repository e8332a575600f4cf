add_library(craterlab_sweep STATIC study.cpp workdir.cpp ingest.cpp driver.cpp local_backend.cpp slurm_backend.cpp
            report/table.cpp report/points.cpp report/ensemble.cpp report/report_tables.cpp report/porosity_poisson_table.cpp
            report/scaling_table.cpp report/convergence_table.cpp report/extrapolation_table.cpp report/published_table.cpp report/figures.cpp report/html_report.cpp)
target_include_directories(craterlab_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(craterlab_sweep PUBLIC craterlab_engine craterlab_db craterlab_analysis)
target_compile_definitions(craterlab_sweep PRIVATE CRATERLAB_ANALYSIS_DIR="${CMAKE_SOURCE_DIR}/analysis")

add_executable(sweep cli/main.cpp cli/run_command.cpp cli/status_command.cpp cli/results_command.cpp
               cli/expand_command.cpp cli/report_command.cpp)
target_link_libraries(sweep PRIVATE craterlab_sweep CLI11::CLI11)
add_dependencies(sweep crater)
