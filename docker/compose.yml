# EHS Rig on one host: one container per process of the valve loop
# (docs/containers.md). From the repository root:
#
#   docker-compose -f docker/compose.yml up --build      (or: docker compose ...)
#   docker-compose -f docker/compose.yml down -v
#
# Secure by default (DDS-Security, docs/security.md): the one-shot service
# `keystore` runs first and, when the keystore directory (EHS_KEYSTORE_DIR,
# default keystore/ at the repository root) has no keystore yet, makes one
# with ehs-pki: the rig CA and one identity per container. It then writes
# KEYSTORE/deploy/<identity>/, a keystore holding only the CA certificate, the
# signed governance and permissions, and that one identity's key and
# certificate; each container mounts its own, read-only, at /etc/ehs/keystore
# and runs with --keystore (payloads encrypted: the rig file's security
# protection, ENCRYPT by default). No container sees the CA key or another
# role's key; a participant without the rig's credentials is never matched.
# keystore/ is written by root in the keystore container (the CA key stays
# root's, 0600); remove it with `sudo rm -rf keystore` to start afresh.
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
#   EHS_KEYSTORE_DIR  host directory of the keystore (default ../keystore, i.e.
#                   keystore/ at the repository root; .gitignore and
#                   .dockerignore keep it out of git and of every image)
#
# Lifecycle: the plant runs the scenario and exits 0 when it is complete; the
# other services run until stopped. restart: on-failure brings back a service
# that crashed, timed out waiting for its peers (exit 3) or was cut off the
# network (exit 5: every loop input and output unmatched for the rig file's
# exit_when_cut_off_s, so a fresh DDS participant replaces one that `docker
# network connect` would never get rediscovered) or whose DDS-Security
# handshake with another rig process never finished during its start-up
# (exit 7, a Fast DDS 2.9.1 race: a fresh participant handshakes again;
# docs/security.md, "Known limits"); never one that finished or was stopped. A
# supervisor brought back into the running loop starts in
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
  # Real-time scheduling the way containers get it (the rig file's
  # realtime_priority > 0): CAP_SYS_NICE for SCHED_FIFO (it also lifts
  # RLIMIT_RTPRIO, which some Docker daemons cannot raise); nothing broader.
  # No memlock ulimit: this host's daemon refuses to set one ("error setting
  # rlimit type 8: operation not permitted", every container fails to start),
  # so mlockall fails and the fallback line says so. Where the host refuses
  # SCHED_FIFO even so (this one does, to --privileged root), each service
  # logs one line, "real-time scheduling refused (...); running with normal
  # scheduling", and runs on (services/app/realtime_priority.h). ehsctl drops
  # the capability below.
  cap_drop: [ALL]
  cap_add: [SYS_NICE]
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

# The keystore step: no network, root only to write a directory that may belong
# to anyone and to hand the deploy copies to the image's user (uid 10001);
# docker/keystore-init.sh says what it writes. Idempotent: a keystore that
# exists is kept, only its deploy copies are refreshed.
x-keystore-step: &keystore-step
  image: ${EHS_IMAGE:-ehs-rig:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  restart: "no"
  network_mode: none
  user: "0:0"
  read_only: true
  cap_drop: [ALL]
  cap_add: [CHOWN, DAC_OVERRIDE, FOWNER]
  security_opt: ["no-new-privileges:true"]
  tmpfs: ["/tmp:size=1m"]
  volumes:
    - ${EHS_KEYSTORE_DIR:-../keystore}:/var/lib/ehs/keystore
    - ./keystore-init.sh:/usr/local/lib/ehs/keystore-init.sh:ro
  entrypoint: [bash, /usr/local/lib/ehs/keystore-init.sh, /var/lib/ehs/keystore]

services:
  # Identities: NAME:ROLE (configs/security/roles.pbtxt); each service uses the
  # identity named after its role, ehsctl `operator`.
  keystore:
    <<: *keystore-step
    command: [plant:plant, filter:filter, controller:controller, supervisor:supervisor,
              operator:operator]

  supervisor:
    <<: *ehs-service
    command:
      - ehs-supervisor
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --keystore=/etc/ehs/keystore
    volumes:
      - ${EHS_KEYSTORE_DIR:-../keystore}/deploy/supervisor:/etc/ehs/keystore:ro
    depends_on:
      keystore: {condition: service_completed_successfully}

  controller:
    <<: *ehs-service
    command:
      - ehs-controller
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --keystore=/etc/ehs/keystore
      - --controller=${EHS_CONTROLLER:-narc}
      - --trace-out=/var/lib/ehs/recordings/controller.csv
    volumes:
      - ${EHS_KEYSTORE_DIR:-../keystore}/deploy/controller:/etc/ehs/keystore:ro
      - recordings:/var/lib/ehs/recordings
    depends_on:
      keystore: {condition: service_completed_successfully}

  filter:
    <<: *ehs-service
    command:
      - ehs-filter
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --scenario=${EHS_SCENARIO:-condition1_nominal.pbtxt}
      - --gains=${EHS_GAINS:-stable}
      - --health-file=/run/ehs/healthy
      - --keystore=/etc/ehs/keystore
    volumes:
      - ${EHS_KEYSTORE_DIR:-../keystore}/deploy/filter:/etc/ehs/keystore:ro
    depends_on:
      keystore: {condition: service_completed_successfully}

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
      - --keystore=/etc/ehs/keystore
      - --trace-out=/var/lib/ehs/recordings/plant.csv
    volumes:
      - ${EHS_KEYSTORE_DIR:-../keystore}/deploy/plant:/etc/ehs/keystore:ro
      - recordings:/var/lib/ehs/recordings
    depends_on:
      keystore: {condition: service_completed_successfully}
      supervisor: {condition: service_started}
      controller: {condition: service_started}
      filter: {condition: service_started}

  # Operator console, a one-off under the "tools" profile (never started by
  # `up`; docs/ehsctl.md):
  #   docker-compose -f docker/compose.yml run --rm ehsctl status
  #   docker-compose -f docker/compose.yml run --rm ehsctl reset   (then arm, start)
  # Same network, domain and rig file as the services; no health file. As the
  # identity `operator` (the keystore step made it); no dependency on the
  # keystore step, so a one-off never re-runs it.
  ehsctl:
    <<: *ehs-service
    profiles: [tools]
    restart: "no"
    cap_add: []   # not a loop service: no real-time scheduling
    healthcheck: {disable: true}
    entrypoint:
      - ehsctl
      - --rig=${EHS_RIG:-rig/realtime_udp_container.pbtxt}
      - --domain=${EHS_DOMAIN_ID:-0}
      - --keystore=/etc/ehs/keystore
    command: [status]
    volumes:
      - ${EHS_KEYSTORE_DIR:-../keystore}/deploy/operator:/etc/ehs/keystore:ro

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
