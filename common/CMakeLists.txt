# Helpers every part shares: numeric constants and the exact number text.
# Pure C++ with no dependencies, so the core libraries may link it.
add_library(ehs_common STATIC number_text.cpp printable_text.cpp)
target_include_directories(ehs_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_common PRIVATE ehs_warnings)
