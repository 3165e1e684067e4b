# Control laws and signal conditioning. Pure C++: this target must never link
# Fast DDS (checked by tests/controller/CMakeLists.txt).
add_library(ehs_controller STATIC
  model_coefficients.cpp
  sensor_filter.cpp
  reference_generator.cpp
  pid_controller.cpp
  sliding_mode_observer.cpp
  robust_gain.cpp
  adaptive_robust_controller.cpp
  control_law_factory.cpp
  control_law_switcher.cpp
  law_schedule.cpp
)
target_include_directories(ehs_controller PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_controller PUBLIC ehs_proto ehs_common PRIVATE ehs_warnings)
# sqrt/exp in the laws never need errno (arguments are clamped); without the
# errno branch they inline. Results are unchanged.
target_compile_options(ehs_controller PRIVATE -fno-math-errno)
