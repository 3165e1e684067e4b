# Distributed-rig benchmark harness (prints figures; see docs/benchmarks.md).
if(TARGET ehs-rig)
  add_executable(rig_bench rig_bench.cpp)
  target_include_directories(rig_bench PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(rig_bench PRIVATE ehs_rig_launcher CLI11::CLI11 ehs_warnings)
  target_compile_definitions(rig_bench PRIVATE EHS_RIG_BIN="$<TARGET_FILE:ehs-rig>")
  add_dependencies(rig_bench ehs-rig)
endif()
