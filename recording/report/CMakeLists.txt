# ehs-report: reports and plots from recordings (docs/recording.md). The
# metrics reuse the accumulator of ehs-sim and the rig (run/), no DDS.
add_library(ehs_report_core STATIC
  csv_export.cpp
  event_log.cpp
  figures.cpp
  table1_figures.cpp
  plot_data.cpp
  plot_runner.cpp
  recording_metrics.cpp
  timing_report.cpp
)
target_include_directories(ehs_report_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_report_core PUBLIC ehs_recording ehs_run ehs_controller ehs_common
  ehs_topic_conversions ehs_supervisor
  PRIVATE ehs_warnings)

# Plots are drawn by Debian's python3-matplotlib from CSV exports; the script is
# found installed beside the binaries, else in the source tree.
target_compile_definitions(ehs_report_core PRIVATE
  EHS_REPORT_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/ehs_plot.py")
install(FILES ehs_plot.py DESTINATION share/ehs-rig)

add_executable(ehs-report ehs_report_main.cpp)
target_link_libraries(ehs-report PRIVATE ehs_report_core CLI11::CLI11 ehs_warnings)
install(TARGETS ehs-report RUNTIME DESTINATION bin)
