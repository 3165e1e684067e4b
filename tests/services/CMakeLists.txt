# services/: unit tests without DDS (conversions, timing, rig config, the
# in-memory bus and the loop logic on it) and multi-process integration tests
# (label `integration`, each on its own DDS domain so they run in parallel).
if(NOT TARGET ehs_rig_base)
  return()  # EHS_BUILD_DDS=OFF: services/ is not built
endif()
ehs_add_test(services_base_test
  SOURCES conversions_test.cpp timing_classifier_test.cpp latency_histogram_test.cpp
          arrival_watchdog_test.cpp rig_config_test.cpp in_memory_bus_test.cpp
          cpu_wakeup_latency_test.cpp cpu_affinity_test.cpp writer_pairing_test.cpp
          endpoint_matches_test.cpp handshake_watch_test.cpp
          sequence_guard_test.cpp run_epoch_test.cpp
  LIBS ehs_rig_base
  LABELS unit)

# The registries (laws, modes, commands) against their enums in the IDL.
ehs_add_test(services_vocabulary_test
  SOURCES vocabulary_test.cpp
  LIBS ehs_rig_base ehs_supervisor
  LABELS unit)
target_compile_definitions(services_vocabulary_test PRIVATE
  EHS_TOPICS_IDL="${CMAKE_SOURCE_DIR}/idl/ehs_topics.idl")

# Keyed topics hash one key to one instance (the lost final report's cause).
ehs_add_test(services_topic_key_test
  SOURCES topic_key_test.cpp
  LIBS ehs_rig_dds
  LABELS unit)

ehs_add_test(services_loop_test
  SOURCES rig_loop_test.cpp sequence_sanity_test.cpp plant_restart_node_test.cpp
          loop_settings_test.cpp
  LIBS ehs_rig_nodes ehs_sim_core
  LABELS unit)

ehs_add_test(services_supervisor_node_test
  SOURCES supervisor_node_test.cpp
  LIBS ehs_rig_nodes
  LABELS unit)

# Issue 5: a supervisor joining a running loop, and the cut-off timer.
ehs_add_test(services_rejoin_test
  SOURCES rejoin_test.cpp
  LIBS ehs_rig_dds
  LABELS unit)

# The run traces: background writer, files read back bit for bit.
ehs_add_test(services_trace_files_test
  SOURCES trace_files_test.cpp
  LIBS ehs_rig_dds
  LABELS unit)

# The services' two-step real-time scheduling (services/app/realtime_priority.h).
ehs_add_test(services_priority_test
  SOURCES service_priority_test.cpp
  LIBS ehs_rig_dds
  LABELS unit)

ehs_add_test(services_rig_runner_test
  SOURCES rig_runner_test.cpp
  LIBS ehs_rig_launcher
  LABELS unit)

# Multi-process tests: the real executables over Fast DDS, one domain per test.
if(TARGET ehsctl)
  ehs_add_test(services_rejoin_integration_test
    SOURCES rejoin_integration_test.cpp
    LIBS ehs_rig_launcher
    LABELS integration)
  target_compile_definitions(services_rejoin_integration_test PRIVATE
    EHS_RIG_BIN_DIR="$<TARGET_FILE_DIR:ehs-rig>" EHS_SIM_BIN="$<TARGET_FILE:ehs-sim>"
    EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
  add_dependencies(services_rejoin_integration_test ehs-rig ehs-sim ehsctl)
endif()
set(EHS_RIG_TEST_DEFS EHS_RIG_BIN_DIR="$<TARGET_FILE_DIR:ehs-rig>" EHS_SIM_BIN="$<TARGET_FILE:ehs-sim>")
ehs_add_test(services_integration_test
  SOURCES rig_integration_test.cpp
  LIBS ehs_rig_launcher fastrtps
  LABELS integration)
target_compile_definitions(services_integration_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_integration_test ehs-rig ehs-sim)

# ehs-rig table1: rigs side by side equal ehs-sim; a failed run names itself.
ehs_add_test(services_rig_table1_test
  SOURCES rig_table1_integration_test.cpp
  LIBS ehs_rig_launcher
  LABELS integration)
target_compile_definitions(services_rig_table1_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_rig_table1_test ehs-rig ehs-sim)

# Not ehs_add_test: these measure wall-clock timing, so they also run serially.
add_executable(services_realtime_test rig_realtime_test.cpp)
target_include_directories(services_realtime_test PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(services_realtime_test PRIVATE ehs_rig_launcher GTest::gtest_main ehs_warnings)
gtest_discover_tests(services_realtime_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration RUN_SERIAL TRUE)
target_compile_definitions(services_realtime_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_realtime_test ehs-rig ehs-sim)

# The loop topics' timing QoS per reader role (no participant needed).
ehs_add_test(services_loop_timing_qos_test
  SOURCES loop_timing_qos_test.cpp
  LIBS ehs_rig_dds
  LABELS unit)

# Where the real-time loop's DDS deadline is checked: the writer offers and
# counts, the reader requests only if asked (two participants, domains 177-178).
ehs_add_test(services_loop_deadline_test
  SOURCES loop_deadline_integration_test.cpp
  LIBS ehs_rig_dds
  LABELS integration)

# ehs-recorder (docs/recording.md). The loop logic without DDS and the wire
# bytes (PubSubType::serialize = recording/cdr_codec.h); then the real
# recorder on the rig. Domains 210-214 and 220: the brief asked for
# 240-254, but Fast DDS (and idl/ehs_rig.proto's domain_id max) stops at 232.
ehs_add_test(services_recorder_unit_test
  SOURCES recorder_node_test.cpp ${CMAKE_SOURCE_DIR}/tests/recording/cdr_fill.cpp
    ${CMAKE_SOURCE_DIR}/tests/recording/recording_test_support.cpp
  LIBS ehs_rig_recorder ehs_topic_pubsub ehs_topic_schemas
  LABELS unit)
ehs_add_test(services_recorder_integration_test
  SOURCES recorder_integration_test.cpp
  LIBS ehs_rig_launcher ehs_report_core fastrtps
  LABELS integration)
target_compile_definitions(services_recorder_integration_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_recorder_integration_test ehs-rig ehs-recorder ehs-sim)
# A rig recording read by the official Python readers (tests/recording/python),
# field for field against ehs-report's C++ dump. Domain 214.
add_test(NAME services_recorder_official_readers
  COMMAND ${CMAKE_SOURCE_DIR}/tests/recording/python/official_readers_test.sh
          ${CMAKE_BINARY_DIR}/venv/bin/python3 $<TARGET_FILE:ehs-report> rig
          $<TARGET_FILE:ehs-rig> ${EHS_CONFIG_DIR} 214)
set_tests_properties(services_recorder_official_readers PROPERTIES LABELS integration TIMEOUT 300)
# 18 rig runs of 2 s with figures: about a minute or two; in the default suite too.
# Not ehs_add_test: two labels (gtest_discover_tests cannot pass a list), so
# the tests are found in the source and labelled here.
add_executable(services_recorder_table1_test recorder_table1_test.cpp)
target_include_directories(services_recorder_table1_test PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(services_recorder_table1_test PRIVATE ehs_rig_launcher ehs_recording
  GTest::gtest_main ehs_warnings)
gtest_add_tests(TARGET services_recorder_table1_test TEST_LIST EHS_RECORDER_TABLE1_TESTS)
set_tests_properties(${EHS_RECORDER_TABLE1_TESTS} PROPERTIES LABELS "integration;slow" TIMEOUT 900)
target_compile_definitions(services_recorder_table1_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_recorder_table1_test ehs-rig ehs-recorder ehs-sim)

# Real-time supervisor fault test (issue 4): wall-clock timing, so serial too.
add_executable(services_supervisor_realtime_test supervisor_realtime_fault_test.cpp)
target_include_directories(services_supervisor_realtime_test PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(services_supervisor_realtime_test PRIVATE ehs_rig_launcher GTest::gtest_main
  ehs_warnings)
gtest_discover_tests(services_supervisor_realtime_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration RUN_SERIAL TRUE)
target_compile_definitions(services_supervisor_realtime_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_supervisor_realtime_test ehs-rig ehs-sim)

# Issue 11: no orphans, no stale shared memory (multi-process, domains 225-227).
ehs_add_test(services_orphan_integration_test
  SOURCES orphan_integration_test.cpp
  LIBS ehs_rig_launcher
  LABELS integration)
target_compile_definitions(services_orphan_integration_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_orphan_integration_test ehs-rig ehs-sim)
# Issue 11, finding 5: input defects and the latched-fault exit code (domain 228).
if(TARGET ehsctl)
  ehs_add_test(services_input_defects_test
    SOURCES input_defects_integration_test.cpp
    LIBS ehs_rig_launcher
    LABELS integration)
  target_compile_definitions(services_input_defects_test PRIVATE ${EHS_RIG_TEST_DEFS}
    EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
  add_dependencies(services_input_defects_test ehs-rig ehs-sim ehsctl ehs-filter)
endif()
# Issue 11: an incompatible QoS on a loop input, named (domain 230).
ehs_add_test(services_qos_mismatch_test
  SOURCES qos_mismatch_integration_test.cpp
  LIBS ehs_rig_launcher
  LABELS integration)
target_compile_definitions(services_qos_mismatch_test PRIVATE ${EHS_RIG_TEST_DEFS})
add_dependencies(services_qos_mismatch_test ehs-rig ehs-sim)
# Issue 11, finding 3: a dead plant or filter is a FAULT on the wall clock
# (domain 231). Wall-clock timing, so serial (its tests share the domain).
if(TARGET ehsctl)
  add_executable(services_loop_watchdog_test loop_watchdog_integration_test.cpp)
  target_include_directories(services_loop_watchdog_test PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(services_loop_watchdog_test PRIVATE ehs_rig_launcher GTest::gtest_main
    ehs_warnings)
  gtest_discover_tests(services_loop_watchdog_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS integration RUN_SERIAL TRUE)
  target_compile_definitions(services_loop_watchdog_test PRIVATE ${EHS_RIG_TEST_DEFS}
    EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
  add_dependencies(services_loop_watchdog_test ehs-rig ehs-sim ehsctl)
endif()

# Issue 11: a repeatedly stopped controller takes no peer down on the default
# shared-memory rig (domain 215; ~25 s).
if(TARGET ehsctl)
  ehs_add_test(services_stopped_peer_test
    SOURCES stopped_peer_integration_test.cpp
    LIBS ehs_rig_launcher
    LABELS integration)
  target_compile_definitions(services_stopped_peer_test PRIVATE ${EHS_RIG_TEST_DEFS}
    EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
  add_dependencies(services_stopped_peer_test ehs-rig ehs-sim ehsctl)
endif()

# Issue 11, finding 3: a restarted plant rejoins without restarting the rig
# (domain 218; its tests share it, so serial).
if(TARGET ehsctl)
  add_executable(services_plant_restart_test plant_restart_integration_test.cpp)
  target_include_directories(services_plant_restart_test PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(services_plant_restart_test PRIVATE ehs_rig_launcher GTest::gtest_main
    ehs_warnings)
  gtest_discover_tests(services_plant_restart_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS integration RUN_SERIAL TRUE)
  target_compile_definitions(services_plant_restart_test PRIVATE ${EHS_RIG_TEST_DEFS}
    EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
  add_dependencies(services_plant_restart_test ehs-rig ehs-sim ehsctl)
endif()

# No file in services/ over 300 lines.
add_test(NAME services_file_length
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/file_length_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(services_file_length PROPERTIES LABELS unit)
# Issue 11, finding 1: an intruder writing on each loop topic of a lockstep
# rig (domain 232; its tests share it, so serial).
add_executable(services_loop_intruder_test loop_intruder_integration_test.cpp)
target_include_directories(services_loop_intruder_test PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(services_loop_intruder_test PRIVATE ehs_rig_launcher GTest::gtest_main
  ehs_warnings)
gtest_discover_tests(services_loop_intruder_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration RUN_SERIAL TRUE)
target_compile_definitions(services_loop_intruder_test PRIVATE ${EHS_RIG_TEST_DEFS}
  INTRUDER_BIN="$<TARGET_FILE:security-intruder>" EHSCTL_BIN="$<TARGET_FILE:ehsctl>")
add_dependencies(services_loop_intruder_test ehs-rig ehs-sim security-intruder ehsctl)
