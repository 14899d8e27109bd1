# Speed is measured here, never in unit tests. (The README's timings were
# measured with LTO: configure with -DDEDSTREAM_BENCH_LTO=ON to compare.)
add_executable(engine_compare engine_compare.cpp)
target_link_libraries(engine_compare PRIVATE dedstream_lib)

find_package(benchmark REQUIRED)
add_executable(kernels_bench kernels_bench.cpp)
target_link_libraries(kernels_bench PRIVATE dedstream_lib benchmark::benchmark)

add_executable(work_plane_cost work_plane_cost.cpp)
target_link_libraries(work_plane_cost PRIVATE dedstream_lib)

add_executable(contact_law_compare contact_law_compare.cpp)
target_link_libraries(contact_law_compare PRIVATE dedstream_lib)

add_executable(polydisperse_compare polydisperse_compare.cpp)
target_link_libraries(polydisperse_compare PRIVATE dedstream_lib)

add_executable(gas_cost gas_cost.cpp)
target_link_libraries(gas_cost PRIVATE dedstream_lib)

add_executable(densest_point densest_point.cpp)
target_link_libraries(densest_point PRIVATE dedstream_lib)

add_executable(substrate_compare substrate_compare.cpp)
target_link_libraries(substrate_compare PRIVATE dedstream_lib)

# The laser's standard errors against the spread over seeds (docs/notes/2026-12-25-laser-errors.md).
add_executable(laser_errors laser_errors.cpp)
target_link_libraries(laser_errors PRIVATE dedstream_lib)

# Small runs as whole processes against /bin/true, their observers' cost, and parallel_for's threshold
# (issue 27); it times build/dedstream, which it builds first.
add_executable(small_runs small_runs.cpp)
target_link_libraries(small_runs PRIVATE dedstream_lib)
target_compile_definitions(small_runs PRIVATE DEDSTREAM_CLI="$<TARGET_FILE:dedstream>")
add_dependencies(small_runs dedstream)

foreach(bench engine_compare kernels_bench work_plane_cost contact_law_compare polydisperse_compare gas_cost
              densest_point substrate_compare small_runs laser_errors)
  dedstream_defaults(${bench})
  if(DEDSTREAM_BENCH_LTO)
    dedstream_link_time_optimised(${bench})
  endif()
endforeach()
