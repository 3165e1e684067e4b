# The in-process closed loop, Table 1 and the ehs-sim CLI (metrics: run/).
add_library(ehs_sim_core STATIC closed_loop.cpp table1.cpp trace_writer.cpp)
target_include_directories(ehs_sim_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_sim_core PUBLIC ehs_run ehs_plant_sim ehs_controller ehs_supervisor ehs_config ehs_common Threads::Threads
  PRIVATE ehs_warnings)

add_executable(ehs-sim ehs_sim_main.cpp)
target_link_libraries(ehs-sim PRIVATE ehs_sim_core ehs_sim_recording ehs_report_core CLI11::CLI11
  ehs_warnings)
target_compile_definitions(ehs-sim PRIVATE EHS_VERSION="${PROJECT_VERSION}")
install(TARGETS ehs-sim RUNTIME DESTINATION bin)
