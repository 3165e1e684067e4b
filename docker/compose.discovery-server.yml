# EHS Rig across hosts without multicast: a Fast DDS discovery server
# (fast-discovery-server from fastdds-tools, shipped in the image) and the
# services as its clients (docs/containers.md).
#
# NOT SECURE, unlike compose.yml: Fast DDS 2.9.1 cannot run DDS-Security
# through a discovery server (secure clients never match, with an insecure or
# a secure server; docs/security.md, known limits). Anyone who reaches these
# hosts' UDP ports can read and command the loop: use it only on a closed,
# trusted network. Across hosts with credentials, use multicast discovery
# with --keystore (README, "Security").
#
# Every container uses the host's network (network_mode: host): a participant
# announces the addresses it can be reached at, and only the host's own
# addresses are reachable from another host (a bridge network's are not).
# Transport is UDP, never shared memory: containers on one host still have
# separate /dev/shm (see compose.yml).
#
# One host, everything:
#   docker-compose -f docker/compose.discovery-server.yml up --build
# Several hosts (same file and image everywhere; --no-deps because the peers
# run elsewhere), e.g. server, supervisor and plant on A, the rest on B:
#   A$ EHS_SITE_RIG=/etc/ehs/rig.pbtxt docker-compose -f docker/compose.discovery-server.yml up -d --no-deps discovery supervisor plant
#   B$ EHS_SITE_RIG=/etc/ehs/rig.pbtxt docker-compose -f docker/compose.discovery-server.yml up -d --no-deps controller filter
# where /etc/ehs/rig.pbtxt on every host is the shipped
# configs/rig/lockstep_discovery_server.pbtxt with server_address set to A's
# IPv4 address (discovery.server_address must be a dotted quad).
#
# Settings from the environment (or an .env file next to this one):
#   EHS_IMAGE            image (default ehs-rig:latest)
#   EHS_SITE_RIG         rig file on the host, mounted for every service (default
#                        ../configs/rig/lockstep_discovery_server.pbtxt: UDP,
#                        server at 127.0.0.1:11811, i.e. one host)
#   EHS_DISCOVERY_PORT   UDP port of the server (default 11811); must equal
#                        discovery.server_port in the rig file
#   EHS_DOMAIN_ID, EHS_SCENARIO, EHS_GAINS, EHS_CONTROLLER as in compose.yml
#
# Firewall (every host, UDP in): 11811 on the server's host; for domain d,
# 7400+250d+10+2p and 7400+250d+11+2p for each participant p on that host
# (p = 0, 1, ... in start order; domain 0 with up to 10 participants per host:
# 7410-7429). No multicast is needed.

x-ehs-service: &ehs-service
  image: ${EHS_IMAGE:-ehs-rig:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  restart: on-failure
  network_mode: host
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  stop_signal: SIGTERM
  stop_grace_period: 5s
  volumes:
    - ${EHS_SITE_RIG:-../configs/rig/lockstep_discovery_server.pbtxt}:/etc/ehs/rig.pbtxt:ro
  tmpfs: ["/run/ehs:size=64k,uid=10001,gid=10001,mode=0755"]
  # Healthy = every input delivering (the rig services keep --health-file
  # fresh, see compose.yml); the discovery server overrides this below.
  healthcheck:
    test: ["CMD-SHELL", "f=/run/ehs/healthy; [ -f $$f ] && [ $$(( $$(date +%s) - $$(stat -c %Y $$f) )) -le 3 ]"]
    interval: 2s
    timeout: 1s
    retries: 2
    start_period: 35s

services:
  # Server id 0: its GUID prefix is the one the services expect
  # (services/pubsub/dds_participant.cpp).
  discovery:
    <<: *ehs-service
    command:
      - fast-discovery-server
      - --server-id=0
      - --port=${EHS_DISCOVERY_PORT:-11811}
    # No inputs: healthy while its process runs and is not stopped or a zombie.
    healthcheck:
      test: ["CMD-SHELL", "read -r _ _ s _ </proc/1/stat && [ \"$$s\" != T ] && [ \"$$s\" != t ] && [ \"$$s\" != Z ]"]
      interval: 2s
      timeout: 1s
      retries: 2
      start_period: 2s

  supervisor:
    <<: *ehs-service
    command:
      - ehs-supervisor
      - --rig=/etc/ehs/rig.pbtxt
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
    depends_on:
      discovery: {condition: service_healthy}

  controller:
    <<: *ehs-service
    command:
      - ehs-controller
      - --rig=/etc/ehs/rig.pbtxt
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --controller=${EHS_CONTROLLER:-narc}
      - --trace-out=/var/lib/ehs/recordings/controller.csv
    volumes:
      - ${EHS_SITE_RIG:-../configs/rig/lockstep_discovery_server.pbtxt}:/etc/ehs/rig.pbtxt:ro
      - recordings:/var/lib/ehs/recordings
    depends_on:
      discovery: {condition: service_healthy}

  filter:
    <<: *ehs-service
    command:
      - ehs-filter
      - --rig=/etc/ehs/rig.pbtxt
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
    depends_on:
      discovery: {condition: service_healthy}

  plant:
    <<: *ehs-service
    command:
      - ehs-plant
      - --rig=/etc/ehs/rig.pbtxt
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --trace-out=/var/lib/ehs/recordings/plant.csv
    volumes:
      - ${EHS_SITE_RIG:-../configs/rig/lockstep_discovery_server.pbtxt}:/etc/ehs/rig.pbtxt:ro
      - recordings:/var/lib/ehs/recordings
    depends_on:
      discovery: {condition: service_healthy}
      # started, not healthy: their health needs the plant's samples
      supervisor: {condition: service_started}
      controller: {condition: service_started}
      filter: {condition: service_started}

volumes:
  recordings:
