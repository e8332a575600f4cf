add_library(craterlab_analysis STATIC power_law_fit.cpp pi_scaling.cpp)
target_include_directories(craterlab_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(craterlab_analysis PUBLIC Eigen3::Eigen)
