# Speed is measured here, never in unit tests.
add_executable(engine_throughput engine_throughput.cpp)
target_link_libraries(engine_throughput PRIVATE dedstream_lib)

find_package(benchmark REQUIRED)
add_executable(kernels_bench kernels_bench.cpp)
target_link_libraries(kernels_bench PRIVATE dedstream_lib benchmark::benchmark)
