# ehsctl: formatting (unit) and the real command line against real services (integration).
if(NOT TARGET ehsctl)
  return()  # EHS_BUILD_DDS=OFF
endif()
ehs_add_test(dashboard_view_test
  SOURCES dashboard_view_test.cpp
  LIBS ehs_dashboard_view ehs_controller
  LABELS unit)

ehs_add_test(ehsctl_integration_test
  SOURCES ehsctl_integration_test.cpp
  LIBS ehs_rig_launcher fastrtps
  LABELS integration)
target_include_directories(ehsctl_integration_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/services)
target_compile_definitions(ehsctl_integration_test PRIVATE
  EHS_RIG_BIN_DIR="$<TARGET_FILE_DIR:ehs-rig>" EHS_SIM_BIN="$<TARGET_FILE:ehs-sim>"
  EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
add_dependencies(ehsctl_integration_test ehsctl ehs-rig)
