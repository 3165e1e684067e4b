# The OpenSSL calls Fast DDS's AES-GCM-GMAC plugin makes per protected sample
# (prints figures; see docs/benchmarks.md, "Secure rig against the insecure one").
find_package(OpenSSL REQUIRED)
add_executable(session_key_cost session_key_cost.cpp)
target_link_libraries(session_key_cost PRIVATE OpenSSL::Crypto ehs_warnings)
