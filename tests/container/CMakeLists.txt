# Containerised tests (docs/containers.md): run whenever a Docker engine is
# reachable, reported as skipped (exit 77, "SKIPPED: why") when it is not.
# `ctest -LE container` leaves them out; EHS_CONTAINER_TESTS=0 skips them.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(EHS_CONTAINER_TEST ${CMAKE_CURRENT_SOURCE_DIR}/container_test.py)
set(EHS_CONTAINER_IMAGE "ehs-rig:ctest" CACHE STRING "Image tag the container tests build")

# The image must ship every rig program this build makes.
set(expect)
foreach(prog ehs-sim ehs-rig ehs-plant ehs-filter ehs-controller ehs-supervisor ehs-report
    ehs-recorder ehsctl)
  if(TARGET ${prog})
    list(APPEND expect --expect ${prog})
  endif()
endforeach()

add_test(NAME container.image
  COMMAND ${Python3_EXECUTABLE} ${EHS_CONTAINER_TEST} image
    --source-dir ${CMAKE_SOURCE_DIR} --image ${EHS_CONTAINER_IMAGE}
    --log-dir ${CMAKE_CURRENT_BINARY_DIR} ${expect})
add_test(NAME container.compose_config
  COMMAND ${Python3_EXECUTABLE} ${EHS_CONTAINER_TEST} compose-config
    --source-dir ${CMAKE_SOURCE_DIR})

# The rogue of issue 10's test 8: tests/security's intruder (no credentials),
# run from this build tree in a container of the image (never shipped in it).
set(intruder)
if(TARGET security-intruder)
  set(intruder --intruder $<TARGET_FILE:security-intruder>)
endif()

# The compose tests reuse the image container.image built in this ctest run
# (fixture ehs_image: `ctest -R container.nominal` builds it first too).
foreach(t nominal rogue-control kill-controller disconnect restart)
  string(REPLACE "-" "_" name ${t})
  add_test(NAME container.${name}
    COMMAND ${Python3_EXECUTABLE} ${EHS_CONTAINER_TEST} ${t}
      --source-dir ${CMAKE_SOURCE_DIR} --image ${EHS_CONTAINER_IMAGE}
      --log-dir ${CMAKE_CURRENT_BINARY_DIR} ${intruder})
  set_tests_properties(container.${name} PROPERTIES
    FIXTURES_REQUIRED ehs_image LABELS container SKIP_RETURN_CODE 77
    RESOURCE_LOCK docker_engine TIMEOUT 420)
endforeach()
set_tests_properties(container.image PROPERTIES FIXTURES_SETUP ehs_image)

# A first image build takes minutes (base image, packages, full compile); the
# script bounds each step below the ctest timeout so its teardown still runs.
# One Docker engine: the container tests never run concurrently.
set_tests_properties(container.image PROPERTIES TIMEOUT 2400)
set_tests_properties(container.compose_config PROPERTIES TIMEOUT 120)
set_tests_properties(container.image container.compose_config PROPERTIES
  LABELS container SKIP_RETURN_CODE 77 RESOURCE_LOCK docker_engine)
