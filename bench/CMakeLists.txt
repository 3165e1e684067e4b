# Benchmarks (Google Benchmark). Results and the commands that produce them: docs/benchmarks.md.
foreach(dir core services security)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
