# Core benchmarks: plant, controller, in-process simulator (no DDS).

# One 1 ms plant step at the default sub-step.
add_executable(bench_plant plant_step_bench.cpp)
target_include_directories(bench_plant PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_plant PRIVATE ehs_plant_sim ehs_common benchmark::benchmark ehs_warnings)

# One NARC / DRC / PID update, and whole 20 s closed-loop runs (real-time factor).
add_executable(bench_core core_bench.cpp)
target_include_directories(bench_core PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_core PRIVATE ehs_sim_core ehs_config benchmark::benchmark ehs_warnings)

# The exact number text of the trace rows against snprintf("%.17g").
add_executable(bench_number_text number_text_bench.cpp)
target_include_directories(bench_number_text PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(bench_number_text PRIVATE ehs_common benchmark::benchmark ehs_warnings)
