# DDS-Security without DDS (docs/security.md): the role table, the generated
# governance and permissions documents, the keystore layout and the checks of
# a process's key material (OpenSSL's C API). The Fast DDS properties are
# services/pubsub/security_settings.*.
find_package(OpenSSL REQUIRED)
add_library(ehs_security STATIC
  role_table.cpp
  keystore.cpp
  key_material.cpp
  security_documents.cpp)
target_include_directories(ehs_security PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_security PUBLIC ehs_config ehs_proto OpenSSL::Crypto PRIVATE ehs_warnings)

# Next to ehs-rig and the services, where scripts/ehs-pki looks for it.
add_executable(ehs-security-docs ehs_security_docs_main.cpp)
target_link_libraries(ehs-security-docs PRIVATE ehs_security CLI11::CLI11 ehs_warnings)
set_target_properties(ehs-security-docs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/services)
install(TARGETS ehs-security-docs RUNTIME DESTINATION bin)
# ehs-pki, beside it in the build tree (ehs-rig --secure runs it for a throw-away keystore).
configure_file(${CMAKE_SOURCE_DIR}/scripts/ehs-pki ${CMAKE_BINARY_DIR}/services/ehs-pki COPYONLY)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/ehs-pki DESTINATION bin)
