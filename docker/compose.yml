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
#                   the container or a name in configs/; default
#                   rig/realtime_udp_container.pbtxt; rig/lockstep_udp.pbtxt
#                   gives the ehs-sim trajectory bit for bit)
#   EHS_SCENARIO    scenario file (default condition1_nominal.pbtxt)
#   EHS_GAINS       gains preset or ControllerConfig file (default stable, as ehs-sim)
#   EHS_CONTROLLER  control law of ehs-controller: pid, drc or narc (default narc)
#
# Lifecycle: the plant runs the scenario and exits 0 when it is complete; the
# other services run until stopped. restart: on-failure brings back a service
# that crashed, timed out waiting for its peers (exit 3) or was cut off the
# network (exit 5: every loop input and output unmatched for the rig file's
# exit_when_cut_off_s, so a fresh DDS participant replaces one that `docker
# network connect` would never get rediscovered), never one that finished or
# was stopped. A supervisor brought back into the running loop starts in
# STANDBY ("joined a running loop"), valve null, until `ehsctl arm` and
# `ehsctl start`.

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
  # The health file lives on a tmpfs (the root filesystem is read-only).
  tmpfs: ["/run/ehs:size=64k,uid=10001,gid=10001,mode=0755"]
  # Healthy = the service's loop is alive AND every input topic delivered new
  # samples within the last stats period without a liveliness loss: the
  # service rewrites /run/ehs/healthy on each stats report (stats_period_s,
  # 1 s) when that holds and removes it otherwise (--health-file,
  # services/app/service_shell.h). Older than 3 s = a hung loop. So a
  # supervisor whose controller died, or a controller cut off the network, is
  # unhealthy; a service still waiting for its peers is "starting"
  # (start_period covers the rig file's 30 s startup_timeout_s).
  healthcheck:
    test: ["CMD-SHELL", "f=/run/ehs/healthy; [ -f $$f ] && [ $$(( $$(date +%s) - $$(stat -c %Y $$f) )) -le 3 ]"]
    interval: 2s
    timeout: 1s
    retries: 2
    start_period: 35s

services:
  supervisor:
    <<: *ehs-service
    command:
      - ehs-supervisor
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy

  controller:
    <<: *ehs-service
    command:
      - ehs-controller
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --controller=${EHS_CONTROLLER:-narc}
      - --trace-out=/var/lib/ehs/recordings/controller.csv
    volumes:
      - recordings:/var/lib/ehs/recordings

  filter:
    <<: *ehs-service
    command:
      - ehs-filter
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy

  # Started last, right after the others (not after they are healthy: their
  # health needs the plant's samples). Sample 0 waits for the whole chain,
  # startup_timeout_s at most; the others wait as long for their first input.
  plant:
    <<: *ehs-service
    command:
      - ehs-plant
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --trace-out=/var/lib/ehs/recordings/plant.csv
    volumes:
      - recordings:/var/lib/ehs/recordings
    depends_on: [supervisor, controller, filter]

  # Operator console, a one-off under the "tools" profile (never started by
  # `up`; docs/ehsctl.md):
  #   docker-compose -f docker/compose.yml run --rm ehsctl status
  #   docker-compose -f docker/compose.yml run --rm ehsctl reset   (then arm, start)
  # Same network, domain and rig file as the services; no health file.
  ehsctl:
    <<: *ehs-service
    profiles: [tools]
    restart: "no"
    healthcheck: {disable: true}
    entrypoint:
      - ehsctl
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
    command: [status]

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
