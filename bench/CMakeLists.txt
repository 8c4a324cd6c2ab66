add_executable(bench_exchange bench_exchange.cpp)
target_link_libraries(bench_exchange PRIVATE mpsfem_adapter benchmark::benchmark)

add_executable(bench_mps bench_mps.cpp)
target_link_libraries(bench_mps PRIVATE mpsfem_mps)
target_compile_definitions(bench_mps PRIVATE MPSFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_fem bench_fem.cpp)
target_link_libraries(bench_fem PRIVATE mpsfem_fem benchmark::benchmark)

add_executable(bench_mps_run bench_mps_run.cpp)
target_link_libraries(bench_mps_run PRIVATE mpsfem_mps)
target_compile_definitions(bench_mps_run PRIVATE MPSFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
