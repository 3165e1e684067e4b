# DDS-Security (docs/security.md): the role table and documents, the checks of
# key material (unit), the secure rig against intruders (integration).
if(NOT TARGET ehs_security)
  return()
endif()
ehs_add_test(security_role_table_test
  SOURCES role_table_test.cpp
  LIBS ehs_security
  LABELS unit)
target_compile_definitions(security_role_table_test PRIVATE
  EHS_TOPIC_NAMES_HEADER="${CMAKE_SOURCE_DIR}/services/topics/topic_names.h")

ehs_add_test(security_key_material_test
  SOURCES key_material_test.cpp
  LIBS ehs_security
  LABELS unit)
target_compile_definitions(security_key_material_test PRIVATE
  EHS_PKI="$<TARGET_FILE_DIR:ehs-security-docs>/ehs-pki")
add_dependencies(security_key_material_test ehs-security-docs)

if(NOT TARGET ehs_rig_launcher)
  return()  # EHS_BUILD_DDS=OFF
endif()
ehs_add_test(security_settings_test
  SOURCES security_settings_test.cpp
  LIBS ehs_rig_dds
  LABELS unit)

# The intruder of the integration tests: a Fast DDS program of our own with
# the rig's topic names and QoS profiles (tests 1-4 of issue 10).
add_executable(security-intruder security_intruder.cpp)
target_include_directories(security-intruder PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(security-intruder PRIVATE ehs_rig_dds ehs_topic_pubsub ehs_proto CLI11::CLI11
  ehs_warnings)

ehs_add_test(security_integration_test
  SOURCES security_integration_test.cpp
  LIBS ehs_rig_launcher
  LABELS integration)
target_compile_definitions(security_integration_test PRIVATE
  EHS_RIG_BIN_DIR="$<TARGET_FILE_DIR:ehs-rig>" EHS_SIM_BIN="$<TARGET_FILE:ehs-sim>"
  EHS_INTRUDER_BIN="$<TARGET_FILE:security-intruder>" EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
add_dependencies(security_integration_test ehs-rig ehs-sim ehsctl security-intruder ehs-security-docs)
