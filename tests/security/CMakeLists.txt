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
