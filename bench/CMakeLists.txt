add_executable(bench_throughput throughput.cpp)
target_link_libraries(bench_throughput PRIVATE craterlab_engine CLI11::CLI11)
