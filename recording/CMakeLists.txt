# Recordings (docs/recording.md): MCAP files whose messages are the rig's DDS
# samples as CDR, described by ros2msg schemas generated from
# idl/ehs_topics.idl. No DDS library: the generated types and fastcdr only, so
# ehs-sim and ehs-report link it as well as ehs-recorder.
add_subdirectory(mcap)

add_library(ehs_recording STATIC
  ros2msg_decoder.cpp
  run_info.cpp
  run_recording.cpp
  run_writer.cpp
)
target_include_directories(ehs_recording PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_recording PUBLIC ehs_mcap ehs_topic_types ehs_proto
  PRIVATE ehs_topic_schemas ehs_common ehs_warnings)

# ehs-sim runs recorded as the rig records them, from the loop samples of
# run/ (never the simulator itself), still no DDS.
add_library(ehs_sim_recording STATIC sim_recorder.cpp)
target_link_libraries(ehs_sim_recording PUBLIC ehs_recording ehs_run ehs_controller
  ehs_topic_conversions PRIVATE ehs_warnings)

add_subdirectory(report)
