#!/usr/bin/env python3
"""Containerised tests of EHS Rig (docs/containers.md), called by ctest.

  container_test.py image --source-dir DIR [--image TAG] [--expect PROG ...]
      builds docker/Dockerfile; every shipped program answers --help as the
      non-root user; ehs-sim writes a trace into a named volume on a private
      network; teardown leaves no container, network or volume behind.
  container_test.py compose-config --source-dir DIR
      the compose files parse and name the services the rig needs; in
      compose.yml every rig service and ehsctl run with --keystore, wait for
      the keystore step, and mount only their own identity, read-only.
  container_test.py nominal --source-dir DIR [--image TAG] [--intruder BIN]
      docker/compose.yml in lockstep over UDP (rig/lockstep_udp.pbtxt), NARC on
      the nominal scenario, secure from nothing: the keystore step makes the
      keystore in an empty directory and each container mounts only its own
      identity. With --intruder (tests/security's security-intruder, run in a
      container of the image on the rig's network, no credentials) a rogue
      answers every sensor sample with +8 mA on ehs/valve_command and sends
      estop/start all along: it is never matched, the supervisor's status
      counts no foreign command, and the plant's record and the tracking
      metrics equal ehs-sim's in-process run in the same image bit for bit.
  container_test.py rogue-control --source-dir DIR --intruder BIN
      the control of the above: the same rogue against the same compose rig
      run without --keystore (same rig file, 5 s scenario) is matched and
      moves the plant (commands of exactly +8 mA in the plant's record).
  container_test.py kill-controller | disconnect | restart --source-dir DIR
      real time over UDP (rig/realtime_udp_container.pbtxt): the controller
      container is killed / cut off the network and reconnected (it leaves
      by itself, exit_when_cut_off_s, and its restart policy brings a fresh
      participant back) / crashed and brought back by the restart policy, then
      the supervisor crashes and comes back in STANDBY until arm and start;
      the supervisor's safe state, its log, ehsctl status, the health checks
      and the plant's record say what happened.
  Every one of them tears down and checks that no container, network or
  volume of its compose project is left.

Exit codes: 0 passed, 1 failed, 77 skipped (printed as "SKIPPED: why").
Environment: EHS_CONTAINER_TESTS=0 skips them all; EHS_DOCKER_BUILD_NETWORK
(e.g. host) is passed to docker build --network; EHS_CONTAINER_BUILD_TIMEOUT
bounds the image build (seconds, default 1500).
"""

import json
import os
import re
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docker_harness as h  # noqa: E402

RUN_TIMEOUT_S = 60          # one short-lived container
BASE_TIMEOUT_S = 600        # scripts/build-base-image.sh (45 s measured)
BASE_SCRIPT_TIMEOUT_S = 480  # its own debootstrap bound, so its cleanup runs first
BASE_TAGS = ("debian:bookworm", "debian:bookworm-slim")
RECORDINGS = "/var/lib/ehs/recordings"
IMAGE_UID = "10001"         # docker/Dockerfile
MIN_TRACE_LINES = 100       # a 1 kHz scenario of seconds writes thousands
COMPOSE_SERVICES = ("plant", "filter", "controller", "supervisor")
COMPOSE_UP_TIMEOUT_S = 120   # create network, volume, four containers
LOCKSTEP_RUN_TIMEOUT_S = 300  # 20000 lockstep samples over UDP (~1 min measured)
HEALTHY_TIMEOUT_S = 60       # rig file startup_timeout_s is 30
FAULT_SEEN_TIMEOUT_S = 10    # safe state, health change after a fault
RECOVER_TIMEOUT_S = 40       # restart policy + rejoin + a stats period
REALTIME_END_TIMEOUT_S = 120  # the 20 s scenario, plus start-up
POLL_S = 0.5
RECOVERY_SCENARIO_S = 90     # plant time for fault + recovery + a tail to check
RESTART_SCENARIO_S = 150     # two crashes, two recoveries (ehsctl runs take 5-20 s each) and a tail
# Cut off: participant lease (3 s) + exit_when_cut_off_s (5 s) of the rig file,
# then the restart policy; bounded with room for a busy host.
CUT_OFF_RESTART_TIMEOUT_S = 40
# A controller that restarted while still disconnected only rejoins after its
# startup_timeout_s (30 s) and one more restart.
REJOIN_HEALTHY_TIMEOUT_S = 80
START_ATTEMPTS = 3           # ehsctl start refused for a late request (busy host)
STANDBY_HOLD_S = 3           # a restarted supervisor must stay STANDBY this long untouched
MIN_SUPERVISOR_GAP = 500     # samples without any fresh command: the supervisor was gone
EXIT_CUT_OFF = 5             # services/app/service_shell.h kExitCutOff
TAIL_SAMPLES = 1000
KILL_SCENARIO_S = 40
# Busy shared host (load 7 on 2 cores): 100 requests in a row went missing
# with every process alive; at 1000 the 0.5 s liveliness lease of the
# container rig file is what catches a dead or cut-off controller.
MISSES_TO_FAULT = 1000
# idl/ehs_topics.idl CommandSource (services/topics/command_source.h)
SOURCE_REQUEST = 1
SOURCE_HELD_REQUEST = 2
SOURCE_SAFE_NULL = 3
ROGUE_MA = 8.0                # tests/security/security_intruder.cpp kIntruderCurrentMa
CONTROL_SCENARIO_S = 5
KEYSTORE_MOUNT = "/etc/ehs/keystore"  # docker/compose.yml
KEYSTORE_IDENTITIES = {"plant": "plant", "filter": "filter", "controller": "controller",
                       "supervisor": "supervisor"}
# The real-time fault tests (kill, disconnect, restart) run their loop at
# 500 Hz. At the paper's 1 kHz the secure loop over container UDP took about
# 1.6-1.8 of the 2 cores of the 2026-12-18 16:00 host (top: supervisor 41-53 %,
# plant 30-47 %, filter 23-41 % per core); the supervisor's socket queue
# reached 183 kB with 7 056 datagrams dropped by the kernel in 35 s, and in
# CI the loop collapsed into FAULT (1000 consecutive requests missing) before
# any fault was injected. These tests are about the controller's death,
# cut-off and restart, which the rate does not change; the loop's own speed
# at 1 kHz is a benchmark (docs/benchmarks.md). NARC with the stable gains
# tracks at 2 ms as at 1 ms (ehs-sim: M 0.082 / 0.079 mm).
FAULT_TESTS_SAMPLE_TIME_S = 0.002
LOCKSTEP_RIG = "rig/lockstep_udp.pbtxt"
REALTIME_RIG = "rig/realtime_udp_container.pbtxt"


def image_exists(tag):
    return h.run(["docker", "image", "inspect", tag], h.ENGINE_TIMEOUT_S,
                 check=False).returncode == 0


def ensure_base_images(args):
    """Offline machines build the base tags from Debian packages; online ones
    let docker build pull them."""
    if all(image_exists(t) for t in BASE_TAGS):
        return
    script = os.path.join(args.source_dir, "scripts", "build-base-image.sh")
    if os.geteuid() == 0 and shutil.which("debootstrap"):
        h.log("base images missing: running %s" % script)
        start = time.monotonic()
        env = dict(os.environ, EHS_BASE_TIMEOUT=str(BASE_SCRIPT_TIMEOUT_S))
        h.run(["bash", script], BASE_TIMEOUT_S, env=env)
        h.log("base images built in %.0fs" % (time.monotonic() - start))
    else:
        h.log("base images missing and %s cannot run here (needs root and "
              "debootstrap); docker build will try to pull them" % script)


def build_image(args):
    argv = ["docker", "build", "-f", os.path.join(args.source_dir, "docker", "Dockerfile"),
            "--force-rm", "-t", args.image]
    network = os.environ.get("EHS_DOCKER_BUILD_NETWORK")
    if network:
        argv += ["--network", network]
    argv.append(args.source_dir)
    log_path = os.path.join(args.log_dir, "container-image-build.log")
    h.log("building %s (log: %s, bound %ds)" % (args.image, log_path, args.build_timeout))
    start = time.monotonic()
    res = h.run(argv, args.build_timeout, check=False)
    with open(log_path, "w") as f:
        f.write(res.stdout or "")
    if res.returncode != 0:
        tail = "\n".join(res.stdout.splitlines()[-40:])
        raise h.Failure("docker build failed (exit %d), end of %s:\n%s"
                        % (res.returncode, log_path, tail))
    h.log("image built in %.0fs" % (time.monotonic() - start))


def docker_run(t, image, *cmd, extra=(), timeout=RUN_TIMEOUT_S, check=True):
    argv = ["docker", "run", "--rm", "--name", t.name("c%d" % next_index())]
    argv += t.labels() + list(extra) + [image] + list(cmd)
    return h.run(argv, timeout, check=check)


_counter = [0]


def next_index():
    _counter[0] += 1
    return _counter[0]


def test_image(args):
    h.require_engine()
    ensure_base_images(args)
    build_image(args)
    with h.TestRun("image") as t:
        programs = docker_run(t, args.image, "ls", "/opt/ehs/bin").stdout.split()
        h.log("image ships: %s" % " ".join(programs))
        missing = sorted(set(args.expect) - set(programs))
        if missing:
            raise h.Failure("programs built but not in the image: %s" % " ".join(missing))

        for prog in programs:
            res = docker_run(t, args.image, prog, "--help", check=False)
            if res.returncode != 0 or "Usage" not in res.stdout:
                raise h.Failure("%s --help in the image: exit %d\n%s"
                                % (prog, res.returncode, res.stdout[-2000:]))
        docker_run(t, args.image, "fast-discovery-server", "--help")

        uid = docker_run(t, args.image, "id", "-u").stdout.strip()
        if uid != IMAGE_UID:
            raise h.Failure("image runs as uid %s, expected the non-root %s" % (uid, IMAGE_UID))

        if "ehs-sim" in programs:
            net, vol = t.name("net"), t.name("rec")
            h.run(["docker", "network", "create", "--internal"] + t.labels() + [net],
                  RUN_TIMEOUT_S)
            h.run(["docker", "volume", "create"] + t.labels() + [vol], RUN_TIMEOUT_S)
            mount = ["--network", net, "-v", "%s:%s" % (vol, RECORDINGS)]
            trace = RECORDINGS + "/trace.csv"
            docker_run(t, args.image, "ehs-sim", "run", "--out", trace, extra=mount)
            lines = docker_run(t, args.image, "wc", "-l", trace, extra=mount).stdout.split()
            if not lines or not lines[0].isdigit() or int(lines[0]) < MIN_TRACE_LINES:
                raise h.Failure("trace in the volume has %s lines, expected >= %d"
                                % (lines[:1], MIN_TRACE_LINES))
            h.log("ehs-sim wrote a %s-line trace to a volume as uid %s" % (lines[0], uid))


def test_compose_config(args):
    h.require_enabled()
    compose = h.compose_command()
    if compose is None:
        raise h.Skip("no docker compose plugin or docker-compose on PATH")
    docker_dir = os.path.join(args.source_dir, "docker")
    variants = {"compose.yml": ["compose.yml"],
                "compose.discovery-server.yml": ["compose.discovery-server.yml"]}
    env = dict(os.environ)
    for name, files in variants.items():
        argv = list(compose)
        for f in files:
            argv += ["-f", os.path.join(docker_dir, f)]
        res = h.run(argv + ["config", "--services"], RUN_TIMEOUT_S, env=env)
        services = set(res.stdout.split())
        missing = [s for s in COMPOSE_SERVICES if s not in services]
        if missing:
            raise h.Failure("%s lacks services %s (has %s)"
                            % (name, missing, sorted(services)))
        h.log("%s: %s" % (name, " ".join(sorted(services))))
    check_compose_secure(compose, os.path.join(docker_dir, "compose.yml"), env)
    check_compose_realtime(compose, os.path.join(docker_dir, "compose.yml"), env)


def check_compose_realtime(compose, path, env):
    """The loop services get exactly CAP_SYS_NICE (real-time scheduling the
    way containers get it), every other capability dropped, and no ulimit
    (this host's Docker daemon refuses a memlock ulimit: no container would
    start); ehsctl gets no capability."""
    import yaml
    res = h.run(compose + ["-f", path, "--profile", "tools", "config"], RUN_TIMEOUT_S, env=env)
    spec = yaml.safe_load(res.stdout)["services"]
    for service in COMPOSE_SERVICES:
        s = spec[service]
        if s.get("cap_drop") != ["ALL"] or s.get("cap_add") != ["SYS_NICE"]:
            raise h.Failure("%s: %s has cap_drop %s, cap_add %s; expected [ALL] and [SYS_NICE]"
                            % (path, service, s.get("cap_drop"), s.get("cap_add")))
        if s.get("ulimits"):
            raise h.Failure("%s: %s has ulimits %s; expected none" % (path, service, s.get("ulimits")))
    e = spec["ehsctl"]
    if e.get("cap_add") or e.get("ulimits"):
        raise h.Failure("%s: ehsctl has cap_add %s, ulimits %s; expected none"
                        % (path, e.get("cap_add"), e.get("ulimits")))
    h.log("compose.yml: %s with cap_add [SYS_NICE], no ulimits; ehsctl without"
          % " ".join(COMPOSE_SERVICES))


def volume_spec(v):
    """SOURCE:TARGET[:ro] of a volume, short (compose v1) or long (v2) form."""
    if isinstance(v, str):
        return v
    return "%s:%s%s" % (v.get("source"), v.get("target"), ":ro" if v.get("read_only") else "")


def check_compose_secure(compose, path, env):
    """compose.yml as compose resolves it: secure by default, one identity
    per container."""
    import yaml  # PyYAML: docker-compose v1 depends on it
    ks = "/nonexistent/ehs-keystore"
    res = h.run(compose + ["-f", path, "--profile", "tools", "config"], RUN_TIMEOUT_S,
                env=dict(env, EHS_KEYSTORE_DIR=ks))
    spec = yaml.safe_load(res.stdout)["services"]
    if "keystore" not in spec:
        raise h.Failure("%s has no keystore step" % path)
    wanted = dict(KEYSTORE_IDENTITIES, ehsctl="operator")
    for service, identity in wanted.items():
        s = spec[service]
        argv = (s.get("entrypoint") or []) + (s.get("command") or [])
        if "--keystore=" + KEYSTORE_MOUNT not in argv:
            raise h.Failure("%s: %s runs without --keystore=%s: %s"
                            % (path, service, KEYSTORE_MOUNT, argv))
        mounts = [volume_spec(v) for v in s.get("volumes", [])]
        mounts = [m for m in mounts if m.startswith(ks)]
        if mounts != ["%s/deploy/%s:%s:ro" % (ks, identity, KEYSTORE_MOUNT)]:
            raise h.Failure("%s: %s mounts %s of the keystore, expected only deploy/%s "
                            "read-only" % (path, service, mounts, identity))
        if service != "ehsctl" and \
                s.get("depends_on", {}).get("keystore", {}).get("condition") \
                != "service_completed_successfully":
            raise h.Failure("%s: %s does not wait for the keystore step" % (path, service))
    h.log("compose.yml: %s run with --keystore, each mounting only its own identity"
          % " ".join(sorted(wanted)))

    # From a fresh clone (README): the default keystore is keystore/ at the
    # repository root, which neither git nor an image build context takes in.
    env = {k: v for k, v in env.items() if k != "EHS_KEYSTORE_DIR"}
    res = h.run(compose + ["-f", path, "config"], RUN_TIMEOUT_S, env=env)
    step = [volume_spec(v) for v in yaml.safe_load(res.stdout)["services"]["keystore"]["volumes"]]
    root = os.path.realpath(os.path.join(os.path.dirname(path), ".."))
    default = os.path.join(root, "keystore") + ":/var/lib/ehs/keystore"
    if default not in [m[:-len(":rw")] if m.endswith(":rw") else m for m in step]:
        raise h.Failure("%s: keystore step mounts %s, expected %s by default" % (path, step, default))
    for ignore, entry in ((".gitignore", "/keystore/"), (".dockerignore", "keystore")):
        with open(os.path.join(root, ignore)) as f:
            if entry not in f.read().split():
                raise h.Failure("%s does not list %s: the keystore could leave the host"
                                % (ignore, entry))
    h.log("default keystore %s/keystore, kept out of git and of the image context" % root)


class Rig:
    """One docker/compose.yml project of a test run, driven with bounded calls."""

    def __init__(self, t, args, name, rig, domain, duration_s=None, sample_time_s=None):
        self.compose = h.compose_command()
        if self.compose is None:
            raise h.Skip("no docker compose plugin or docker-compose on PATH")
        if not image_exists(args.image):
            raise h.Failure("image %s missing: run the container.image test first" % args.image)
        self.t, self.image = t, args.image
        self.file = os.path.join(args.source_dir, "docker", "compose.yml")
        self.project = t.name(name)
        self.files = ["-f", self.file]
        self.rig_file = rig
        self.ids = {}
        self.duration_s = duration_s  # None: the shipped 20 s scenario
        scenario = "condition1_nominal.pbtxt"
        if duration_s is not None:
            scenario = self.longer_scenario(args, duration_s, sample_time_s)
            rig = "/etc/ehs/rig.pbtxt"
        t.add_project(self.compose + self.files, self.project)
        # Secure from nothing: a keystore directory that does not exist yet.
        self.keystore = os.path.join(os.path.abspath(args.log_dir), self.project, "keystore")
        if os.path.lexists(self.keystore):
            raise h.Failure("%s exists before the run" % self.keystore)
        t.add_dir(self.keystore, args.image)
        self.domain = domain
        self.env = dict(os.environ, EHS_IMAGE=args.image, EHS_RIG=rig,
                        EHS_DOMAIN_ID=str(domain), EHS_CONTROLLER="narc", EHS_GAINS="stable",
                        EHS_SCENARIO=scenario, EHS_KEYSTORE_DIR=self.keystore)
        self.t0 = time.monotonic()

    def longer_scenario(self, args, duration_s, sample_time_s=None):
        """The nominal scenario lasting duration_s (room for a fault and a
        recovery), with sample time sample_time_s if given, and escalating to
        FAULT after MISSES_TO_FAULT missing requests, mounted into every
        service by a compose override file."""
        src = os.path.join(args.source_dir, "configs", "condition1_nominal.pbtxt")
        with open(src) as f:
            text = f.read()
        text, n = re.subn(r"(?m)^duration_s: .*$", "duration_s: %g" % duration_s, text)
        if n != 1:
            raise h.Failure("%s: no duration_s line to replace" % src)
        if sample_time_s is not None:
            text, n = re.subn(r"(?m)^sample_time_s: .*$", "sample_time_s: %g" % sample_time_s, text)
            if n != 1:
                raise h.Failure("%s: no sample_time_s line to replace" % src)
        # Into the scenario's own supervisor block when it has one (a message
        # field may appear only once in a text file).
        # The loop watchdog at 1 s: the secure real-time container rig (UDP,
        # no real-time scheduling) slips 20-51 ms now and then (measured
        # 2026-12-17), and these tests are about the controller, not the
        # plant or filter (the watchdog's own tests run on the host).
        policy = ("miss_policy { escalate_after_misses: %d } "
                  "loop_watchdog { plant_lost_periods: 1000 filter_lost_periods: 1000 } "
                  % MISSES_TO_FAULT)
        text, n = re.subn(r"(?m)^supervisor \{ ?", "supervisor { " + policy, text, count=1)
        if n == 0:
            text += "\nsupervisor { %s}\n" % policy
        out = os.path.join(os.path.abspath(args.log_dir), self.project)
        os.makedirs(out, exist_ok=True)
        os.chmod(out, 0o755)
        with open(os.path.join(out, "scenario.pbtxt"), "w") as f:
            f.write(text)
        os.chmod(os.path.join(out, "scenario.pbtxt"), 0o644)
        mount = "%s/scenario.pbtxt:/etc/ehs/scenario.pbtxt:ro" % out
        # The rig file of the source tree under test (the image ships the same
        # one when container.image built it from this tree).
        rig_src = os.path.join(args.source_dir, "configs", self.rig_file)
        if sample_time_s is not None:
            # The watchdog (1.5 T) and the DDS deadline (3 T) keep the
            # proportions their defaults have at 1 ms (idl/ehs_rig.proto).
            with open(rig_src) as f:
                rig_text = f.read()
            rig_text, n = re.subn(r"(?m)^timing \{",
                                  "timing {\n  watchdog_period_s: %g\n  deadline_s: %g"
                                  % (1.5 * sample_time_s, 3 * sample_time_s), rig_text, count=1)
            if n != 1:
                raise h.Failure("%s: no timing block to extend" % rig_src)
            rig_src = os.path.join(out, "rig.pbtxt")
            with open(rig_src, "w") as f:
                f.write(rig_text)
            os.chmod(rig_src, 0o644)
        rig_mount = "%s:/etc/ehs/rig.pbtxt:ro" % rig_src
        override = os.path.join(out, "compose.override.yml")
        with open(override, "w") as f:
            f.write("services:\n")
            for s in COMPOSE_SERVICES + ("ehsctl",):
                f.write("  %s:\n    volumes: [\"%s\", \"%s\"]\n" % (s, mount, rig_mount))
        self.files += ["-f", override]
        return "/etc/ehs/scenario.pbtxt"

    def dc(self, *argv, timeout=RUN_TIMEOUT_S, check=True):
        return h.run(self.compose + self.files + ["-p", self.project] + list(argv),
                     timeout, check=check, env=self.env)

    def insecure(self, args):
        """The same services without --keystore (the control of the rogue
        test only): an override file replacing their commands."""
        import yaml  # PyYAML: docker-compose v1 depends on it
        with open(self.file) as f:
            spec = yaml.safe_load(f)
        out = os.path.join(os.path.abspath(args.log_dir), self.project)
        os.makedirs(out, exist_ok=True)
        override = os.path.join(out, "compose.insecure.yml")
        services = {}
        for s in COMPOSE_SERVICES:
            cmd = [a for a in spec["services"][s]["command"] if not a.startswith("--keystore")]
            if len(cmd) != len(spec["services"][s]["command"]) - 1:
                raise h.Failure("%s: service %s has no single --keystore argument" % (self.file, s))
            services[s] = {"command": cmd}
        with open(override, "w") as f:
            yaml.safe_dump({"services": services}, f)
        self.files += ["-f", override]

    def create(self):
        """Network and containers, nothing started (a rogue can join first).
        --no-deps: compose v1 would otherwise wait for the keystore step,
        which --no-start never runs; `up` runs it."""
        self.dc("up", "--no-start", "--no-build", "--no-deps", *COMPOSE_SERVICES,
                timeout=COMPOSE_UP_TIMEOUT_S)

    def up(self):
        self.dc("up", "-d", "--no-build", timeout=COMPOSE_UP_TIMEOUT_S)
        self.t0 = time.monotonic()
        h.log("[%s] up" % self.project)

    def stamp(self):
        return "t+%.1fs" % (time.monotonic() - self.t0)

    def cid(self, service):
        """Container id (kept: docker restart and the restart policy keep it)."""
        if service not in self.ids:
            out = self.dc("ps", "-q", service).stdout.split()
            if not out:
                raise h.Failure("no container for service %s" % service)
            self.ids[service] = out[-1]
        return self.ids[service]

    def inspect(self, service, fmt):
        return h.run(["docker", "inspect", "--format", fmt, self.cid(service)],
                     h.ENGINE_TIMEOUT_S).stdout.strip()

    def health(self, service):
        return self.inspect(service, "{{if .State.Health}}{{.State.Health.Status}}{{end}}")

    def status(self, service):
        """(status, exit code, restart count)"""
        st, code, restarts = self.inspect(
            service, "{{.State.Status}} {{.State.ExitCode}} {{.RestartCount}}").split()
        return st, int(code), int(restarts)

    def logs(self, service):
        return self.dc("logs", "--no-color", service, check=False).stdout

    def wait(self, what, pred, timeout):
        """Polls pred() until true; fails naming what after timeout seconds."""
        end = time.monotonic() + timeout
        while True:
            if pred():
                h.log("[%s] %s: %s" % (self.project, self.stamp(), what))
                return
            if time.monotonic() > end:
                self.dump()
                raise h.Failure("not within %ds: %s" % (timeout, what))
            time.sleep(POLL_S)

    def wait_healthy(self, services, timeout):
        self.wait("healthy: " + " ".join(services),
                  lambda: all(self.health(s) == "healthy" for s in services), timeout)

    def ehsctl(self, *cmd, check=True):
        """The compose one-off `ehsctl` (profile tools) on the rig's network."""
        res = self.dc("run", "--rm", "-T", "ehsctl", *cmd, timeout=RUN_TIMEOUT_S, check=check)
        h.log("[%s] %s: ehsctl %s -> exit %d: %s" % (self.project, self.stamp(), " ".join(cmd),
              res.returncode, " | ".join(res.stdout.strip().splitlines()[-3:])))
        return res

    def ehsctl_status(self):
        """`ehsctl --json status` as a dict (the last JSON line it printed)."""
        res = self.ehsctl("--json", "status")
        lines = [l for l in res.stdout.splitlines() if l.startswith("{")]
        if not lines:
            raise h.Failure("ehsctl --json status printed no JSON:\n" + res.stdout)
        return json.loads(lines[-1])

    def start(self):
        """`ehsctl start`, again (as an operator would) while the supervisor
        refuses it only because the newest request came later than its
        start window (1.5 ms) on a busy host; any other refusal fails."""
        for attempt in range(START_ATTEMPTS):
            res = self.ehsctl("start", check=False)
            if res.returncode == 0:
                return
            if "no valid valve request within" not in res.stdout or attempt + 1 == START_ATTEMPTS:
                raise h.Failure("ehsctl start refused (exit %d):\n%s"
                                % (res.returncode, res.stdout[-1000:]))
            time.sleep(1)

    def operate(self):
        """Clears the latched fault and runs again: reset, arm, start."""
        for cmd in ("reset", "arm"):
            self.ehsctl(cmd)
        self.start()

    def dump(self):
        for s in COMPOSE_SERVICES:
            try:
                h.log("--- %s: %s, health %s" % (s, self.status(s), self.health(s)))
            except h.Failure as e:
                h.log("--- %s: %s" % (s, e))
            h.log("\n".join(self.logs(s).splitlines()[-15:]))

    def read_recording(self, name):
        vol = "%s_recordings" % self.project
        return docker_run(self.t, self.image, "cat", "%s/%s" % (RECORDINGS, name),
                          extra=["-v", "%s:%s:ro" % (vol, RECORDINGS)]).stdout


def read_csv(text):
    lines = text.strip().splitlines()
    header = lines[0].split(",")
    return header, [dict(zip(header, line.split(","))) for line in lines[1:]]


def tracking_metrics(xd, x1):
    """max |e| and mean |e| in mm (as ehs-sim's M and mu, over the whole run)."""
    err = [abs(a - b) * 1e3 for a, b in zip(xd, x1)]
    return max(err), sum(err) / len(err)


class Rogue:
    """security-intruder of the host's build tree in a container of the image
    on the rig's network, without credentials (tests/security)."""

    def __init__(self, t, rig, args):
        self.name = t.name("rogue")
        qos = "/opt/ehs/share/ehs/configs/qos/ehs_qos.xml"
        argv = ["docker", "run", "-d", "--name", self.name] + t.labels()
        argv += ["--network", "%s_rig" % rig.project, "--read-only", "--cap-drop", "ALL",
                 "-v", "%s:/usr/local/bin/security-intruder:ro" % os.path.abspath(args.intruder),
                 args.image, "security-intruder", "--domain", str(rig.domain), "--qos", qos]
        h.run(argv, RUN_TIMEOUT_S)
        h.log("[%s] rogue container %s on %s_rig, domain %d, no credentials"
              % (rig.project, self.name, rig.project, rig.domain))

    def stop(self):
        """Stops it (SIGTERM: it reports) and returns {endpoint: (matched, count)};
        an endpoint refused locally is (None, None)."""
        h.run(["docker", "stop", "--time", "10", self.name], RUN_TIMEOUT_S)
        out = h.run(["docker", "logs", self.name], RUN_TIMEOUT_S).stdout
        h.log("rogue:\n" + out.strip())
        report = {}
        for m in re.finditer(r"^intruder: (\S+ (?:writer|reader)): (?:matched (\d+), \w+ (\d+)"
                             r"|refused locally)", out, re.M):
            report[m.group(1)] = ((int(m.group(2)), int(m.group(3))) if m.group(2) is not None
                                  else (None, None))
        for e in ("ehs/valve_command writer", "ehs/sensor_sample reader"):
            if e not in report:
                raise h.Failure("the rogue did not report its %s:\n%s" % (e, out))
        return report


def check_keystore_mounts(rig):
    """Secure from nothing: the keystore step made the keystore, and each
    container mounts only its own identity (no CA key, no other role's key),
    read-only."""
    st = rig.status("keystore")
    if st[:2] != ("exited", 0):
        raise h.Failure("keystore step: %s\n%s" % (st, rig.logs("keystore")))
    if not os.path.isfile(os.path.join(rig.keystore, "ca", "ca.pem")):
        raise h.Failure("no CA in %s after the keystore step" % rig.keystore)
    for service, identity in KEYSTORE_IDENTITIES.items():
        mounts = json.loads(rig.inspect(service, "{{json .Mounts}}"))
        ks = [m for m in mounts if m["Destination"] == KEYSTORE_MOUNT]
        deploy = os.path.join(rig.keystore, "deploy", identity)
        if len(ks) != 1 or ks[0]["RW"] or os.path.realpath(ks[0]["Source"]) != os.path.realpath(deploy):
            raise h.Failure("%s: keystore mount %s, expected %s read-only" % (service, ks, deploy))
        other = [m["Source"] for m in mounts if m["Destination"] != KEYSTORE_MOUNT
                 and os.path.realpath(m["Source"]).startswith(os.path.realpath(rig.keystore))]
        if other:
            raise h.Failure("%s mounts more of the keystore: %s" % (service, other))
        files = sorted(os.path.relpath(os.path.join(d, f), deploy)
                       for d, _, fs in os.walk(deploy) for f in fs)
        ids = os.listdir(os.path.join(deploy, "identities"))
        if ids != [identity] or any(f.endswith("ca.key") for f in files):
            raise h.Failure("%s sees %s" % (service, files))
        h.log("%s mounts %s read-only: %s" % (service, deploy, " ".join(files)))


# Mode commands (the rogue's estop/start) and requests (its +8 mA) the
# supervisor took or refused; faults it latched (an estop latches one).
FOREIGN_COUNTERS = ("commands_accepted", "commands_rejected", "faults_latched",
                    "rejected_non_finite", "rejected_out_of_range", "rejected_other")


def test_nominal(args):
    h.require_engine()
    with h.TestRun("nominal") as t:
        rig = Rig(t, args, "nominal", LOCKSTEP_RIG, 61)
        rogue = None
        if args.intruder:
            rig.create()
            rogue = Rogue(t, rig, args)
        else:
            h.log("no --intruder: the rig runs without a rogue")
        rig.up()
        rig.wait("plant finished", lambda: rig.status("plant")[0] == "exited",
                 LOCKSTEP_RUN_TIMEOUT_S)
        st = rig.status("plant")
        if st[1] != 0:
            rig.dump()
            raise h.Failure("plant exited %d" % st[1])
        h.log("plant: %s" % [l for l in rig.logs("plant").splitlines() if "stepped" in l][-1:])
        check_keystore_mounts(rig)
        if rogue is not None:
            # A writer's count is its write calls (mode commands go out every
            # 50 ms whether matched or not); what matters is that nothing
            # matched and no sensor sample reached it (so no +8 mA was sent).
            report = rogue.stop()
            matched = {e: v[0] for e, v in report.items() if v[0]}
            heard = report["ehs/sensor_sample reader"][1]
            sent = report["ehs/valve_command writer"][1]
            if matched or heard or sent:
                raise h.Failure("the rogue without credentials was matched (%s), heard %s "
                                "sensor samples, sent %s valve commands" % (matched, heard, sent))
            status = rig.ehsctl_status()
            foreign = {c: status.get(c) for c in FOREIGN_COUNTERS if status.get(c) != 0}
            if foreign:
                raise h.Failure("supervisor status counts foreign commands %s: %s"
                                % (foreign, status))
            if status.get("safe_state") or status.get("fault_history"):
                raise h.Failure("supervisor in a safe state or with a fault history after the "
                                "run (the result cannot equal ehs-sim's): %s" % status)
            h.log("supervisor status: mode %s, %s all 0, no fault (no operator command was "
                  "sent: the rogue's estop/start never arrived)"
                  % (status["mode"], ", ".join(FOREIGN_COUNTERS)))
        rig.dc("stop", "--timeout", "5", timeout=RUN_TIMEOUT_S)
        _, plant = read_csv(rig.read_recording("plant.csv"))

        vol = "%s_recordings" % rig.project
        mount = ["-v", "%s:%s" % (vol, RECORDINGS)]
        sim_out = docker_run(t, args.image, "ehs-sim", "run", "--scenario",
                             "condition1_nominal.pbtxt", "--controller", "narc", "--gains",
                             "stable", "--out", RECORDINGS + "/sim.csv", extra=mount).stdout
        h.log("ehs-sim in the image: %s" % sim_out.strip().splitlines()[-1])
        _, sim = read_csv(rig.read_recording("sim.csv"))

        n = min(len(plant), len(sim))
        if n < len(sim) - 1:
            raise h.Failure("plant record has %d samples, ehs-sim %d" % (len(plant), len(sim)))
        for i in range(n):
            for col in ("x1", "x2", "p1", "p2", "u"):
                if float(plant[i][col]) != float(sim[i][col]):
                    raise h.Failure("sample %d, %s: rig %s, ehs-sim %s (t=%s)"
                                    % (i, col, plant[i][col], sim[i][col], sim[i]["t"]))
        xd = [float(r["xd"]) for r in sim[:n]]
        rig_m = tracking_metrics(xd, [float(r["x1"]) for r in plant[:n]])
        sim_m = tracking_metrics(xd, [float(r["x1"]) for r in sim[:n]])
        if rig_m != sim_m:
            raise h.Failure("metrics differ: rig %r, ehs-sim %r" % (rig_m, sim_m))
        h.log("%d samples bit-exact; M = %.17g mm, mu = %.17g mm in both" % (n, rig_m[0], rig_m[1]))


def test_rogue_control(args):
    """The rogue of test_nominal against the same rig without credentials on
    either side: matched, it hears the loop and its commands reach the rig's
    participants. So the secure run's "never matched" can fail."""
    h.require_engine()
    if not args.intruder:
        raise h.Skip("no --intruder (security-intruder is built with the security tests)")
    with h.TestRun("roguectl") as t:
        # The rig file of test_nominal (its timing gives the QoS the rogue
        # offers and requests), a shorter scenario.
        rig = Rig(t, args, "roguectl", LOCKSTEP_RIG, 65, CONTROL_SCENARIO_S)
        rig.insecure(args)
        rig.create()
        rogue = Rogue(t, rig, args)
        rig.up()
        plant = finish_and_read(rig)
        report = rogue.stop()
        matched, sent = report["ehs/valve_command writer"]
        heard = report["ehs/sensor_sample reader"][1]
        rogue_u = [r for r in plant if float(r["u"]) == ROGUE_MA]
        h.log("insecure rig: rogue matched %s plant(s), sent %s commands, heard %s samples; "
              "%d of %d plant samples applied exactly %g mA"
              % (matched, sent, heard, len(rogue_u), len(plant), ROGUE_MA))
        if not matched or not sent or not heard:
            raise h.Failure("the rogue was not matched by the insecure rig: %s" % report)
        # Matched, heard and heard from: what DDS-Security prevents. The plant
        # itself no longer applies a stranger's commands (it pairs with the
        # supervisor's writer, issue 11 finding 1), so its record shows no
        # +8 mA here either; that is the second line of defence.
        if rogue_u:
            raise h.Failure("the insecure rig's plant applied the rogue's %g mA %d times "
                            "(writer pairing should ignore it)" % (ROGUE_MA, len(rogue_u)))


def sources_after(plant, k):
    """Counts of command sources in the plant's record from sample k on."""
    out = {SOURCE_REQUEST: 0, SOURCE_SAFE_NULL: 0}
    for r in plant:
        if int(r["k"]) >= k:
            out[int(r["source"])] = out.get(int(r["source"]), 0) + 1
    return out


def realtime_rig(t, args, name, domain, duration_s):
    rig = Rig(t, args, name, REALTIME_RIG, domain, duration_s, FAULT_TESTS_SAMPLE_TIME_S)
    rig.up()
    # Healthy = inputs delivering: the sample-0 handshake is over and every hop
    # sees samples (gap of phase 1: real time over UDP never started).
    rig.wait_healthy(COMPOSE_SERVICES, HEALTHY_TIMEOUT_S)
    # A supervisor whose DDS-Security handshake with the controller stalled at
    # start-up (Fast DDS 2.9.1, docs/security.md "Known limits") exits with
    # code 7 and its restart joins the running loop in STANDBY, as designed;
    # the operator then arms and starts it (seen in CI: the disconnect test
    # waited for a fault of a loop that never ran).
    if "joined a running loop" in rig.logs("supervisor"):
        h.log("[%s] %s: the supervisor joined the running loop after a restart; arm and start"
              % (rig.project, rig.stamp()))
        rig.ehsctl("arm")
        rig.start()
    # A safe state already here would make the fault checks below meaningless.
    if safe_state_line(rig) is not None:
        tails = "".join("\n--- %s (last 15 lines)\n%s" % (s, "\n".join(
            rig.logs(s).splitlines()[-15:])) for s in COMPOSE_SERVICES)
        raise h.Failure("supervisor in its safe state before any fault (host too busy for "
                        "the rig file's timing?): %s%s" % (safe_state_line(rig), tails))
    return rig


def safe_state_line(rig):
    """The supervisor's last log line of a latched safe state (FAULT), or None.
    Unlatched "controller stale ... until a fresh request" lines do not count:
    a busy host produces them without any fault."""
    lines = [l for l in rig.logs("supervisor").splitlines()
             if "safe state:" in l and "[FAULT]" in l]
    return lines[-1] if lines else None


def finish_and_read(rig):
    # Bounded by the whole scenario (real time: plant time = wall time) plus
    # the start-up allowance; a 150 s scenario waited on with 120 s from
    # t+30 s ran out in CI.
    timeout = REALTIME_END_TIMEOUT_S + (rig.duration_s or 0)
    rig.wait("plant finished", lambda: rig.status("plant")[0] == "exited", timeout)
    rig.dc("stop", "--timeout", "5", timeout=RUN_TIMEOUT_S)
    _, plant = read_csv(rig.read_recording("plant.csv"))
    log_command_sources(plant)
    return plant


def log_command_sources(plant, bin_samples=5000):
    """Where the plant's commands came from, per bin of samples (source, with
    "late" when it was not the command of that very sample): how a failed
    recovery looked, in the test log."""
    bins = {}
    for r in plant:
        key = r["source"] + ("" if r["fresh"] == "1" else " late")
        b = bins.setdefault(int(r["k"]) // bin_samples, {})
        b[key] = b.get(key, 0) + 1
    for b in sorted(bins):
        h.log("plant samples %d-%d by command source: %s"
              % (b * bin_samples, (b + 1) * bin_samples - 1, sorted(bins[b].items())))


def test_kill_controller(args):
    h.require_engine()
    with h.TestRun("kill") as t:
        rig = realtime_rig(t, args, "kill", 62, KILL_SCENARIO_S)
        h.run(["docker", "kill", rig.cid("controller")], h.ENGINE_TIMEOUT_S)
        h.log("[%s] %s: controller killed" % (rig.project, rig.stamp()))
        rig.wait("supervisor in its safe state", lambda: safe_state_line(rig) is not None,
                 FAULT_SEEN_TIMEOUT_S)
        h.log("supervisor: %s" % safe_state_line(rig))
        if "controller" not in safe_state_line(rig) and "request" not in safe_state_line(rig):
            raise h.Failure("safe state reason does not name the controller: %s"
                            % safe_state_line(rig))
        if rig.status("plant")[0] != "running" or rig.health("plant") != "healthy":
            raise h.Failure("plant not running and healthy after the kill: %s %s"
                            % (rig.status("plant"), rig.health("plant")))
        rig.wait("supervisor unhealthy (no requests)",
                 lambda: rig.health("supervisor") == "unhealthy", FAULT_SEEN_TIMEOUT_S)
        plant = finish_and_read(rig)
        tail = plant[-100:]
        if any(int(r["source"]) != SOURCE_SAFE_NULL or float(r["u"]) != 0.0 for r in tail):
            raise h.Failure("plant's last 100 commands are not the null safe command")
        h.log("plant held on the null safe command to the end (%d samples)" % len(plant))


def request_misses(sup_log):
    found = re.findall(r"ehs/valve_request @ ehs-supervisor: .*?watchdog misses (\d+)", sup_log)
    return int(found[-1]) if found else 0


def test_disconnect(args):
    h.require_engine()
    with h.TestRun("disconnect") as t:
        rig = realtime_rig(t, args, "disconnect", 63, RECOVERY_SCENARIO_S)
        net = "%s_rig" % rig.project
        ctl = rig.cid("controller")
        restarts_before = rig.status("controller")[2]
        h.run(["docker", "network", "disconnect", net, ctl], h.ENGINE_TIMEOUT_S)
        h.log("[%s] %s: controller disconnected" % (rig.project, rig.stamp()))
        rig.wait("supervisor in its latched safe state", lambda: safe_state_line(rig) is not None,
                 FAULT_SEEN_TIMEOUT_S)
        h.log("supervisor: %s" % safe_state_line(rig))
        rig.wait("controller unhealthy (cut off)",
                 lambda: rig.health("controller") == "unhealthy", FAULT_SEEN_TIMEOUT_S)
        restarts_at_connect = rig.status("controller")[2]
        h.run(["docker", "network", "connect", net, ctl], h.ENGINE_TIMEOUT_S)
        h.log("[%s] %s: controller reconnected (restarts so far: %d)"
              % (rig.project, rig.stamp(), restarts_at_connect - restarts_before))
        # The old participant is not rediscovered (Fast DDS 2.9 keeps the
        # interface it had at creation); the controller sees every input and
        # output unmatched, leaves with code 5 after exit_when_cut_off_s, and
        # restart: on-failure starts a fresh participant that joins. No manual
        # restart.
        rig.wait("controller restarted by its policy after the cut-off",
                 lambda: rig.status("controller")[2] > restarts_before, CUT_OFF_RESTART_TIMEOUT_S)
        ctl_log = rig.logs("controller")
        cut_lines = [l for l in ctl_log.splitlines() if "(network cut?)" in l]
        if not cut_lines or ("exiting with code %d" % EXIT_CUT_OFF) not in cut_lines[0]:
            rig.dump()
            raise h.Failure("the controller did not say it left because it was cut off:\n"
                            + "\n".join(ctl_log.splitlines()[-20:]))
        h.log("controller: %s" % cut_lines[0].strip())
        rig.wait_healthy(("controller",), REJOIN_HEALTHY_TIMEOUT_S)
        status = rig.ehsctl("status").stdout
        if "FAULT" not in status:
            raise h.Failure("the reconnect alone left the latch: ehsctl status says\n" + status)
        rig.operate()
        rig.wait_healthy(("supervisor",), RECOVER_TIMEOUT_S)
        plant = finish_and_read(rig)
        misses = request_misses(rig.logs("supervisor"))
        h.log("supervisor counted %d request misses; controller restarted %d time(s) by its "
              "policy" % (misses, rig.status("controller")[2] - restarts_before))
        if misses == 0:
            raise h.Failure("supervisor counted no request misses")
        last = sources_after(plant, int(plant[-1]["k"]) - TAIL_SAMPLES)
        h.log("plant's last %d commands by source: %s" % (TAIL_SAMPLES, last))
        if last.get(SOURCE_REQUEST, 0) == 0:
            raise h.Failure("tracking did not resume after reconnect, reset, arm, start")


def test_restart(args):
    h.require_engine()
    with h.TestRun("restart") as t:
        rig = realtime_rig(t, args, "restart", 64, RESTART_SCENARIO_S)
        pid = rig.inspect("controller", "{{.State.Pid}}")
        os.kill(int(pid), 9)  # a crash, not a docker stop: the restart policy applies
        h.log("[%s] %s: controller (host pid %s) killed by SIGKILL" % (rig.project, rig.stamp(), pid))
        rig.wait("controller restarted by its policy",
                 lambda: rig.status("controller")[2] >= 1, RECOVER_TIMEOUT_S)
        rig.wait_healthy(("controller",), RECOVER_TIMEOUT_S)
        rig.wait("supervisor latched", lambda: safe_state_line(rig) is not None,
                 FAULT_SEEN_TIMEOUT_S)
        status = rig.ehsctl("status").stdout
        if "FAULT" not in status:
            raise h.Failure("a restarted controller cleared the latch: ehsctl status says\n"
                            + status)
        rig.operate()
        rig.wait_healthy(("supervisor",), RECOVER_TIMEOUT_S)

        # The supervisor itself crashes: it comes back in STANDBY (it joined a
        # running loop) and drives nothing until an operator arms and starts it.
        before = rig.ehsctl_status()
        if before["mode"] != "RUNNING":
            raise h.Failure("supervisor not RUNNING before its crash: %s" % before)
        pid = rig.inspect("supervisor", "{{.State.Pid}}")
        os.kill(int(pid), 9)
        h.log("[%s] %s: supervisor (host pid %s) killed by SIGKILL" % (rig.project, rig.stamp(), pid))
        rig.wait("supervisor restarted by its policy",
                 lambda: rig.status("supervisor")[2] >= 1, RECOVER_TIMEOUT_S)
        rig.wait_healthy(("supervisor",), RECOVER_TIMEOUT_S)
        after = rig.ehsctl_status()
        if after["mode"] != "STANDBY" or "joined a running loop" not in after["mode_reason"]:
            raise h.Failure("restarted supervisor is not waiting in STANDBY: %s" % after)
        h.log("restarted supervisor: %s, since: %s" % (after["mode"], after["mode_reason"]))
        time.sleep(STANDBY_HOLD_S)  # fed with requests all along: an auto-run would show now
        held = rig.ehsctl_status()
        if held["mode"] != "STANDBY" or held["commands_forwarded"] != 0:
            raise h.Failure("restarted supervisor left STANDBY without an operator: %s" % held)
        k_standby = held["last_sample_seq"]
        sup_log = rig.logs("supervisor")
        if "mode STANDBY: joined a running loop" not in sup_log:
            raise h.Failure("supervisor log does not say it joined a running loop:\n"
                            + "\n".join(sup_log.splitlines()[-10:]))
        rig.ehsctl("arm")
        rig.start()
        rig.wait_healthy(("supervisor",), RECOVER_TIMEOUT_S)
        plant = finish_and_read(rig)

        gap = first_gap(plant, before["last_sample_seq"], MIN_SUPERVISOR_GAP)
        if gap is None:
            raise h.Failure("no gap of %d samples without commands after sample %d: where was "
                            "the supervisor crash?" % (MIN_SUPERVISOR_GAP, before["last_sample_seq"]))
        window = [r for r in plant if gap <= int(r["k"]) <= k_standby]
        fresh = [r for r in window if r["fresh"] == "1"]
        from_request = [r for r in fresh
                        if int(r["source"]) in (SOURCE_REQUEST, SOURCE_HELD_REQUEST)]
        h.log("samples %d-%d (supervisor gone, then STANDBY): %d commands answered, %d from "
              "requests" % (gap, k_standby, len(fresh), len(from_request)))
        if from_request:
            raise h.Failure("a request reached the plant before arm and start: sample %s"
                            % from_request[0]["k"])
        if not fresh:
            raise h.Failure("the restarted supervisor answered no sample before arm and start")
        last = sources_after(plant, int(plant[-1]["k"]) - TAIL_SAMPLES)
        h.log("plant's last %d commands by source: %s" % (TAIL_SAMPLES, last))
        if last.get(SOURCE_REQUEST, 0) == 0:
            raise h.Failure("the rig did not recover: no request reached the plant at the end")


def first_gap(plant, k_from, min_len):
    """First sample from k_from on that starts min_len samples in a row
    without a fresh command (the supervisor was gone), or None."""
    start = None
    for r in plant:
        k = int(r["k"])
        if k < k_from:
            continue
        if r["fresh"] == "1":
            start = None
            continue
        start = k if start is None else start
        if k - start + 1 >= min_len:
            return start
    return None


TESTS = {"image": test_image, "compose-config": test_compose_config, "nominal": test_nominal,
         "kill-controller": test_kill_controller, "disconnect": test_disconnect,
         "restart": test_restart, "rogue-control": test_rogue_control}

if __name__ == "__main__":
    sys.exit(h.main(TESTS, sys.argv[1:]))
