ehs_add_test(plant_sim_tests
  SOURCES
    cylinder_model_test.cpp
    hydraulic_plant_test.cpp
    convergence_test.cpp
    load_force_test.cpp
    sensor_model_test.cpp
    ziggurat_normal_test.cpp
    open_loop_test.cpp
  LIBS ehs_plant_sim ehs_config
  LABELS unit)

# The plant must stay middleware-free (style lesson 1).
get_target_property(ehs_plant_sim_links ehs_plant_sim LINK_LIBRARIES)
foreach(lib ${ehs_plant_sim_links})
  if(lib MATCHES "fastrtps|fastcdr")
    message(FATAL_ERROR "ehs_plant_sim must not link Fast DDS (found ${lib})")
  endif()
endforeach()
