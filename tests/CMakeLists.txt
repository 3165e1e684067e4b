# Tests mirror the source tree; each folder registers its own executables.
include(GoogleTest)

# ehs_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, its tests
# discovered individually by ctest.
function(ehs_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main ehs_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

foreach(dir common config plant_sim controller supervisor run recording sim security services dashboard_cli bench container)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()

# The control law, the plant and the safety logic stay middleware-free
# (style lesson 1): the configure fails if one of them links Fast DDS.
foreach(lib ehs_controller ehs_plant_sim ehs_supervisor)
  if(TARGET ${lib})
    get_target_property(links ${lib} LINK_LIBRARIES)
    foreach(dep ${links})
      if(dep MATCHES "fastrtps|fastcdr|ehs_topic|ehs_rig")
        message(FATAL_ERROR "${lib} must not link DDS code (found ${dep})")
      endif()
    endforeach()
  endif()
endforeach()
