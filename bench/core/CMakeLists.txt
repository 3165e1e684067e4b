# Core benchmarks: plant, controller, in-process simulator (no DDS).

# One 1 ms plant step at the default sub-step.
add_executable(bench_plant plant_step_bench.cpp)
target_include_directories(bench_plant PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_plant PRIVATE ehs_plant_sim benchmark::benchmark ehs_warnings)
