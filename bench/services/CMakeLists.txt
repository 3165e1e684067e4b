# Distributed-rig benchmark harness (prints figures; see docs/benchmarks.md).
# What rig_bench reads from /proc (tested in tests/bench).
add_library(ehs_bench_proc STATIC proc_stats.cpp)
target_include_directories(ehs_bench_proc PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_bench_proc PRIVATE ehs_warnings)

if(TARGET ehs-rig)
  # The middleware's floor under the rig: the rig's four processes with no work.
  add_executable(floor_ring floor_ring.cpp)
  target_include_directories(floor_ring PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(floor_ring PRIVATE ehs_rig_dds ehs_warnings)

  add_executable(rig_bench rig_bench.cpp)
  target_include_directories(rig_bench PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(rig_bench PRIVATE ehs_bench_proc ehs_rig_launcher CLI11::CLI11 ehs_warnings)
  target_compile_definitions(rig_bench PRIVATE EHS_RIG_BIN="$<TARGET_FILE:ehs-rig>"
    EHS_FLOOR_BIN="$<TARGET_FILE:floor_ring>")
  add_dependencies(rig_bench ehs-rig floor_ring)
endif()
