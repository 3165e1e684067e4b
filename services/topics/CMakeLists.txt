# Core structs <-> topic types (fastcdr only, no DDS): the rig's nodes use it,
# and so does ehs-sim to record its samples as the rig's messages.
add_library(ehs_topic_conversions STATIC conversions.cpp command_source.cpp)
target_include_directories(ehs_topic_conversions PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_topic_conversions PUBLIC ehs_topic_types ehs_controller ehs_supervisor ehs_common
  PRIVATE ehs_warnings)
