# Recording format (docs/recording.md): framed, checksummed Protobuf records.
# Middleware-free: ehs-sim and the DDS recorder both link it.
find_package(ZLIB REQUIRED)

add_library(ehs_recording STATIC
  flush_policy.cpp
  record_convert.cpp
  record_format.cpp
  record_kind.cpp
  record_reader.cpp
  record_writer.cpp
  recording.cpp
  recording_error.cpp
)
target_include_directories(ehs_recording PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_recording PUBLIC ehs_proto PRIVATE ZLIB::ZLIB ehs_warnings)

# ehs-sim runs recorded in the same format, from the loop samples of run/
# (never the simulator itself), still no DDS.
add_library(ehs_sim_recording STATIC sim_recorder.cpp)
target_link_libraries(ehs_sim_recording PUBLIC ehs_recording ehs_run ehs_controller
  PRIVATE ehs_warnings)

add_subdirectory(report)
