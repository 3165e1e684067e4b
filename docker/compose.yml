# EHS Rig on one host: one container per process of the valve loop
# (docs/containers.md). From the repository root:
#
#   docker-compose -f docker/compose.yml up --build      (or: docker compose ...)
#   docker-compose -f docker/compose.yml down -v
#
# Transport: UDP between containers, never shared memory. Each container has
# its own IPC namespace, so Fast DDS data-sharing and the SHM transport (which
# need one /dev/shm) would fall back badly; UDP also keeps every hop on the
# network, where `docker network disconnect` can cut it (the fault tests do)
# and from where a service can move to another host unchanged. The rig files
# used here say `transport: UDP`. Discovery is SPDP multicast, which a Docker
# bridge network carries between its containers; without multicast use
# compose.discovery-server.yml.
#
# Settings from the environment (or an .env file next to this one):
#   EHS_IMAGE       image to run (default ehs-rig:latest, built from docker/Dockerfile)
#   EHS_DOMAIN_ID   DDS domain id (default 0); --domain overrides the rig file
#   EHS_RIG         rig config: clock, transport, discovery, timing (a path in
#                   the container or a name in configs/; default rig/realtime_udp.pbtxt)
#   EHS_SCENARIO    scenario file (default condition1_nominal.pbtxt)
#   EHS_GAINS       gains preset or ControllerConfig file (default stable, as ehs-sim)
#   EHS_CONTROLLER  control law of ehs-controller: pid, drc or narc (default narc)
#
# Lifecycle: the plant runs the scenario and exits 0 when it is complete; the
# other services run until stopped. restart: on-failure brings back a service
# that crashed or timed out waiting for its peers (exit 3), never one that
# finished or was stopped; the supervisor then starts again in its safe state.

x-ehs-service: &ehs-service
  image: ${EHS_IMAGE:-ehs-rig:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  restart: on-failure
  networks: [rig]
  # The services only need their sockets; nothing is written outside the
  # recordings volume.
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  stop_signal: SIGTERM
  stop_grace_period: 5s
  # The service is PID 1 and handles SIGTERM itself. Healthy while its process
  # runs and is not stopped (SIGSTOP) or a zombie: a frozen loop is unhealthy.
  healthcheck:
    test: ["CMD-SHELL", "read -r _ _ s _ </proc/1/stat && [ \"$$s\" != T ] && [ \"$$s\" != t ] && [ \"$$s\" != Z ]"]
    interval: 2s
    timeout: 1s
    retries: 2
    start_period: 2s

services:
  supervisor:
    <<: *ehs-service
    command:
      - ehs-supervisor
      - --rig=${EHS_RIG:-rig/realtime_udp.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}

  controller:
    <<: *ehs-service
    command:
      - ehs-controller
      - --rig=${EHS_RIG:-rig/realtime_udp.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --controller=${EHS_CONTROLLER:-narc}
      - --trace-out=/var/lib/ehs/recordings/controller.csv
    volumes:
      - recordings:/var/lib/ehs/recordings

  filter:
    <<: *ehs-service
    command:
      - ehs-filter
      - --rig=${EHS_RIG:-rig/realtime_udp.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}

  # Started last: sample 0 waits for its command only startup_timeout_s.
  plant:
    <<: *ehs-service
    command:
      - ehs-plant
      - --rig=${EHS_RIG:-rig/realtime_udp.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --trace-out=/var/lib/ehs/recordings/plant.csv
    volumes:
      - recordings:/var/lib/ehs/recordings
    depends_on:
      supervisor: {condition: service_healthy}
      controller: {condition: service_healthy}
      filter: {condition: service_healthy}

networks:
  # The project's own bridge: no port is published, so nothing outside reaches
  # the loop. Not `internal: true`: an internal network gives the containers no
  # default route, so sending to the SPDP multicast group fails and nothing
  # is ever discovered.
  rig: {}

volumes:
  # Run records (CSV) of the plant and the controller, owned by the image's
  # user ehs (uid 10001).
  recordings:
