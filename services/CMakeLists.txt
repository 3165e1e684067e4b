# The DDS side of the rig (docs/distributed-rig.md): topic types generated from
# idl/ehs_topics.idl, conversions, timing, the pub/sub abstraction with its
# in-memory twin, the loop logic of each process, the executables and the
# launcher. Only this folder (and dashboard_cli/) links Fast DDS.

# The topic types (ehs_topic_types, fastcdr only) are generated in idl/,
# beside the PubSubTypes compiled here.
set(EHS_IDL_OUT ${CMAKE_BINARY_DIR}/idl/topics)
set(EHS_IDL_DIR ${EHS_IDL_OUT}/idl)
set(EHS_IDL_PUBSUB ${EHS_IDL_DIR}/ehs_topicsPubSubTypes.h ${EHS_IDL_DIR}/ehs_topicsPubSubTypes.cxx)
add_library(ehs_topic_pubsub STATIC ${EHS_IDL_PUBSUB})
target_include_directories(ehs_topic_pubsub SYSTEM PUBLIC ${EHS_IDL_OUT} ${EHS_IDL_DIR})
add_dependencies(ehs_topic_pubsub ehs_topic_codegen)
target_link_libraries(ehs_topic_pubsub PUBLIC ehs_topic_types fastrtps)

# --- No DDS: conversions, timing classification, rig config, in-memory bus.
add_library(ehs_rig_base STATIC
  timing/timing_classifier.cpp
  timing/latency_histogram.cpp
  timing/arrival_watchdog.cpp
  timing/topic_monitor.cpp
  timing/writer_pairing.cpp
  pubsub/endpoint_matches.cpp
  pubsub/handshake_watch.cpp
  timing/sequence_guard.cpp
  timing/run_epoch.cpp
  app/rig_config.cpp
  app/cpu_wakeup_latency.cpp
  app/cpu_affinity.cpp)
target_include_directories(ehs_rig_base PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_rig_base PUBLIC ehs_topic_conversions ehs_config ehs_proto ehs_common
  ehs_controller PRIVATE ehs_warnings)

# --- No DDS: the loop logic of each process over the pub/sub interface.
add_library(ehs_rig_nodes STATIC
  nodes/loop_settings.cpp
  nodes/plant_node.cpp
  nodes/filter_node.cpp
  nodes/controller_node.cpp
  nodes/supervisor_node.cpp)
target_link_libraries(ehs_rig_nodes PUBLIC ehs_rig_base ehs_plant_sim ehs_controller
  ehs_supervisor PRIVATE ehs_warnings)

# --- DDS: participant and typed endpoints, the application skeleton (app/service_main.h), run records.
add_library(ehs_rig_dds STATIC
  pubsub/dds_participant.cpp
  pubsub/locator_preference.cpp
  pubsub/loop_timing_qos.cpp
  pubsub/qos_mismatch.cpp
  pubsub/security_settings.cpp
  app/cut_off.cpp
  app/health_file.cpp
  app/log_line.cpp
  app/realtime_priority.cpp
  app/service_config.cpp
  app/service_loop.cpp
  app/service_main.cpp
  app/service_options.cpp
  app/service_reporter.cpp
  app/start_gate.cpp
  app/stop_signal.cpp
  app/trace_files.cpp)
target_link_libraries(ehs_rig_dds PUBLIC ehs_rig_nodes ehs_security ehs_topic_pubsub fastrtps CLI11::CLI11
  Threads::Threads PRIVATE ehs_warnings)

foreach(svc plant filter controller supervisor)
  add_executable(ehs-${svc} main/ehs_${svc}_main.cpp)
  target_link_libraries(ehs-${svc} PRIVATE ehs_rig_dds ehs_warnings)
  install(TARGETS ehs-${svc} RUNTIME DESTINATION bin)
endforeach()

# --- The launcher: ehs-rig run / table1.
add_library(ehs_rig_launcher STATIC
  launcher/child_process.cpp
  launcher/launcher_reports.cpp
  launcher/rig_processes.cpp
  launcher/handshake_retry.cpp
  launcher/rig_runner.cpp
  launcher/rig_startup.cpp
  launcher/run_guardian.cpp
  launcher/run_records.cpp
  launcher/secure_rig.cpp
  launcher/stale_shm.cpp
  launcher/work_dir.cpp)
target_link_libraries(ehs_rig_launcher PUBLIC ehs_rig_dds ehs_sim_core PRIVATE ehs_warnings)
add_executable(ehs-rig main/ehs_rig_main.cpp)
target_link_libraries(ehs-rig PRIVATE ehs_rig_launcher ehs_warnings)
# The launcher starts the services from its own directory.
add_dependencies(ehs-rig ehs-plant ehs-filter ehs-controller ehs-supervisor)
install(TARGETS ehs-rig RUNTIME DESTINATION bin)

# --- The recorder (docs/recording.md): loop logic and run metadata without
# DDS (ehs_rig_recorder), the executable with it.
add_library(ehs_rig_recorder STATIC
  recorder/recorder_node.cpp
  recorder/rig_header.cpp)
target_link_libraries(ehs_rig_recorder PUBLIC ehs_rig_base ehs_recording ehs_sim_recording
  PRIVATE ehs_warnings)
add_executable(ehs-recorder main/ehs_recorder_main.cpp)
target_link_libraries(ehs-recorder PRIVATE ehs_rig_recorder ehs_rig_dds ehs_warnings)
target_compile_definitions(ehs-recorder PRIVATE EHS_VERSION="${PROJECT_VERSION}")
install(TARGETS ehs-recorder RUNTIME DESTINATION bin)
# ehs-rig records through ehs-recorder and draws the table1 figures.
target_link_libraries(ehs_rig_launcher PUBLIC ehs_report_core)
add_dependencies(ehs-rig ehs-recorder)
