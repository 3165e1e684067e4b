add_library(ehs_config STATIC config_loader.cpp config_error.cpp)
target_include_directories(ehs_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_config PUBLIC ehs_proto PRIVATE ehs_controller ehs_common ehs_warnings)
target_compile_definitions(ehs_config PUBLIC EHS_CONFIG_DIR="${EHS_CONFIG_DIR}")
