# MCAP container (https://mcap.dev/spec) written and read from the
# specification: no MCAP library is packaged in Debian. zlib for the CRC-32,
# Debian's libzstd for chunk compression. No middleware, no message types.
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(ehs_mcap STATIC mcap_format.cpp mcap_reader.cpp mcap_writer.cpp
  ../flush_policy.cpp ../recording_error.cpp)
# flush_policy and recording_error are shared with recording/ (one copy here).
target_include_directories(ehs_mcap PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD ehs_warnings)
