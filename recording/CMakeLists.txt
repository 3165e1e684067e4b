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
