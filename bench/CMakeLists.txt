# The workload driver of bench/run (wetgran vs LAMMPS, particle-steps per second), its probe of the
# two CPUs, and the Google Benchmark micro-benchmarks of the hot loop (*_bench.cpp).
add_executable(wetgran_workload workload.cpp)
target_link_libraries(wetgran_workload PRIVATE wetgran_io CLI11::CLI11 fmt::fmt)
set_target_properties(wetgran_workload PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Whether the two logical CPUs are two cores or one core's two hardware threads (bench/run).
find_package(Threads REQUIRED)
add_executable(wetgran_core_sharing core_sharing.cpp)
target_link_libraries(wetgran_core_sharing PRIVATE fmt::fmt Threads::Threads)
target_compile_options(wetgran_core_sharing PRIVATE -fno-tree-vectorize)
set_target_properties(wetgran_core_sharing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(benchmark QUIET)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(benchmark_FOUND AND bench_sources)
  add_executable(wetgran_bench ${bench_sources})
  target_link_libraries(wetgran_bench PRIVATE wetgran_io benchmark::benchmark benchmark::benchmark_main)
  set_target_properties(wetgran_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
