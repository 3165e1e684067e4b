ehs_add_test(recording_mcap_test
  SOURCES mcap_test.cpp recording_test_support.cpp
  LIBS ehs_mcap
  LABELS unit)

ehs_add_test(recording_test
  SOURCES run_recording_test.cpp cdr_fill.cpp recording_test_support.cpp
  LIBS ehs_recording ehs_topic_schemas
  LABELS unit)

ehs_add_test(recording_report_test
  SOURCES report_test.cpp recording_test_support.cpp
  LIBS ehs_report_core ehs_sim_recording ehs_sim_core ehs_config
  LABELS unit)

# ehs-report through its real command line, on recordings of real ehs-sim runs.
add_executable(make_sim_recording make_sim_recording.cpp)
target_link_libraries(make_sim_recording PRIVATE ehs_sim_recording ehs_sim_core ehs_config ehs_warnings)
add_test(NAME ehs_report_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ehs_report_cli_test.sh $<TARGET_FILE:ehs-report>
          $<TARGET_FILE:make_sim_recording>)
set_tests_properties(ehs_report_cli PROPERTIES LABELS unit TIMEOUT 300)

# The official Python readers (PyPI mcap and mcap-ros2-support, pinned in
# python/requirements.txt) in a virtual environment in the build tree, made by
# the build itself so a fresh clone gets it (the system stays clean; PyPI must
# be reachable). Python3 is found again here: imported targets are per folder.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(EHS_VENV ${CMAKE_BINARY_DIR}/venv)
set(EHS_VENV_PYTHON ${EHS_VENV}/bin/python3)
set(EHS_VENV_STAMP ${EHS_VENV}/requirements.stamp)
add_custom_command(
  OUTPUT ${EHS_VENV_STAMP}
  COMMAND Python3::Interpreter -m venv ${EHS_VENV}
  COMMAND ${EHS_VENV_PYTHON} -m pip install --quiet --disable-pip-version-check
          -r ${CMAKE_CURRENT_SOURCE_DIR}/python/requirements.txt
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/python/requirements.txt ${EHS_VENV_STAMP}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/requirements.txt
  COMMENT "Python venv with the official MCAP readers (${EHS_VENV})"
  VERBATIM)
add_custom_target(ehs_python_venv ALL DEPENDS ${EHS_VENV_STAMP})

# An ehs-sim recording read by the official readers, field for field against
# ehs-report's C++ dump (the rig's: tests/services, integration).
add_test(NAME recording_official_readers_sim
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/official_readers_test.sh ${EHS_VENV_PYTHON}
          $<TARGET_FILE:ehs-report> sim $<TARGET_FILE:ehs-sim> ${EHS_CONFIG_DIR})
set_tests_properties(recording_official_readers_sim PROPERTIES LABELS unit TIMEOUT 300)

# The five Python lines of docs/recording.md, run as written with the official
# packages, their output against ehs-report's CSV of the same recording.
add_test(NAME recording_doc_python
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/doc_python_test.sh ${EHS_VENV_PYTHON}
          $<TARGET_FILE:ehs-report> $<TARGET_FILE:ehs-sim> ${EHS_CONFIG_DIR}
          ${PROJECT_SOURCE_DIR}/docs/recording.md)
set_tests_properties(recording_doc_python PROPERTIES LABELS unit TIMEOUT 300)
