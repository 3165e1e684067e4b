# The true plant: cylinder, valve, friction, load, sensors, open-loop driver.
# Middleware-free by design: this target must never link Fast DDS.
add_library(ehs_plant_sim STATIC
  plant_parameters.cpp
  load_force.cpp
  hydraulic_plant.cpp
  sensor_model.cpp
  ziggurat_normal.cpp
  open_loop.cpp
)
target_include_directories(ehs_plant_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_plant_sim PUBLIC ehs_proto PRIVATE ehs_common ehs_warnings)
# sqrt never sees a negative argument here (cylinder_model.h), so the errno
# path it would otherwise check after every call is dead weight. The RK4
# stages are one latency-bound scalar chain: SLP vectorisation only pairs p1
# with p2 through shuffles that lengthen it (about 10 % slower, bench_plant).
target_compile_options(ehs_plant_sim PRIVATE -fno-math-errno -fno-tree-slp-vectorize)

# Step-halving study of the integrator sub-step (docs/plant-model.md).
add_executable(plant_step_halving step_halving_main.cpp)
target_link_libraries(plant_step_halving PRIVATE ehs_plant_sim ehs_common ehs_warnings)
