# The vocabulary of a run, shared by sim/, recording/ and services/: the loop
# sample, the Table 1 case and the tracking metrics. Below all three, so none
# of them reaches into another for it. No DDS, no simulator.
add_library(ehs_run STATIC tracking_metrics.cpp)
target_include_directories(ehs_run PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_run PUBLIC ehs_proto PRIVATE ehs_common ehs_warnings)
