#!/usr/bin/env python3
"""Containerised tests of EHS Rig (docs/containers.md), called by ctest.

  container_test.py image --source-dir DIR [--image TAG] [--expect PROG ...]
      builds docker/Dockerfile; every shipped program answers --help as the
      non-root user; ehs-sim writes a trace into a named volume on a private
      network; teardown leaves no container, network or volume behind.
  container_test.py compose-config --source-dir DIR
      the compose files parse and name the services the rig needs.

Exit codes: 0 passed, 1 failed, 77 skipped (printed as "SKIPPED: why").
Environment: EHS_CONTAINER_TESTS=0 skips them all; EHS_DOCKER_BUILD_NETWORK
(e.g. host) is passed to docker build --network; EHS_CONTAINER_BUILD_TIMEOUT
bounds the image build (seconds, default 1500).
"""

import os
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


TESTS = {"image": test_image, "compose-config": test_compose_config}

if __name__ == "__main__":
    sys.exit(h.main(TESTS, sys.argv[1:]))
