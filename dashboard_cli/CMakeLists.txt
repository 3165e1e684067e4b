# ehsctl: the operator's command line (docs/ehsctl.md). Built with the DDS part.
if(NOT TARGET ehs_rig_dds)
  return()
endif()
# Pure formatting (no DDS): unit-tested in tests/dashboard_cli.
add_library(ehs_dashboard_view STATIC dashboard_view.cpp)
target_include_directories(ehs_dashboard_view PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_dashboard_view PUBLIC ehs_topic_types
  PRIVATE ehs_controller ehs_supervisor ehs_rig_base ehs_warnings)

add_executable(ehsctl ehsctl_main.cpp dashboard_client.cpp)
target_link_libraries(ehsctl PRIVATE ehs_dashboard_view ehs_rig_dds ehs_supervisor CLI11::CLI11
  ehs_warnings)
install(TARGETS ehsctl RUNTIME DESTINATION bin)
