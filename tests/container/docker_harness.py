"""Harness of the containerised tests: a reachable Docker engine or a clear skip,
bounded commands, and a teardown that removes everything a run created.

Every container, network and volume a run creates carries the labels
org.ehs-rig.test.run=<run id> and org.ehs-rig.test.pid=<pid>; compose projects
are named after the run id, so `compose down -v` plus a label sweep finds them
all. A run killed too hard for its own teardown (SIGKILL from a ctest timeout)
is swept by the next run: objects whose pid no longer lives on this host go.
"""

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

SKIP_CODE = 77  # ctest SKIP_RETURN_CODE
LABEL_RUN = "org.ehs-rig.test.run"
LABEL_PID = "org.ehs-rig.test.pid"
LABEL_HOST = "org.ehs-rig.test.host"
ENGINE_TIMEOUT_S = 20
CLEANUP_TIMEOUT_S = 60


class Skip(Exception):
    """The test cannot run here; the message says why."""


class Failure(Exception):
    """The test ran and found something wrong."""


def log(msg):
    print(msg, flush=True)


def run(args, timeout, check=True, capture=True, env=None):
    """Runs a command with a hard bound. Returns CompletedProcess (text)."""
    try:
        res = subprocess.run(args, timeout=timeout, text=True, env=env,
                             stdout=subprocess.PIPE if capture else None,
                             stderr=subprocess.STDOUT if capture else None)
    except subprocess.TimeoutExpired:
        raise Failure("timed out after %ds: %s" % (timeout, " ".join(args)))
    if check and res.returncode != 0:
        tail = "\n".join((res.stdout or "").splitlines()[-40:])
        raise Failure("exit %d: %s\n%s" % (res.returncode, " ".join(args), tail))
    return res


def require_enabled():
    if os.environ.get("EHS_CONTAINER_TESTS", "1") == "0":
        raise Skip("EHS_CONTAINER_TESTS=0 in the environment")


def require_engine():
    """Raises Skip unless a Docker CLI and engine answer within a bound."""
    require_enabled()
    if shutil.which("docker") is None:
        raise Skip("no docker CLI on PATH")
    try:
        res = subprocess.run(["docker", "info", "--format", "{{.ServerVersion}}"],
                             timeout=ENGINE_TIMEOUT_S, text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    except subprocess.TimeoutExpired:
        raise Skip("Docker engine did not answer within %ds" % ENGINE_TIMEOUT_S)
    if res.returncode != 0:
        first = (res.stderr.strip().splitlines() or ["docker info failed"])[0]
        raise Skip("no Docker engine reachable: %s" % first)
    return res.stdout.strip()


def compose_command():
    """The compose CLI: the v2 plugin if present, else docker-compose v1."""
    if shutil.which("docker"):
        try:
            probe = subprocess.run(["docker", "compose", "version"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   timeout=ENGINE_TIMEOUT_S)
            if probe.returncode == 0:
                return ["docker", "compose"]
        except subprocess.TimeoutExpired:
            pass
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    return None


def _pid_alive(pid):
    """True while the process exists and is not a zombie."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return True


def _ids(kind, label_filter):
    """ids of containers / networks / volumes matching a label filter."""
    if kind == "container":
        args = ["docker", "ps", "-aq", "--filter", "label=" + label_filter]
    elif kind == "network":
        args = ["docker", "network", "ls", "-q", "--filter", "label=" + label_filter]
    else:
        args = ["docker", "volume", "ls", "-q", "--filter", "label=" + label_filter]
    res = run(args, CLEANUP_TIMEOUT_S, check=False)
    return [line for line in res.stdout.split() if line]


def _remove(kind, ids):
    if not ids:
        return
    if kind == "container":
        args = ["docker", "rm", "-f", "-v"]
    elif kind == "network":
        args = ["docker", "network", "rm"]
    else:
        args = ["docker", "volume", "rm", "-f"]
    run(args + ids, CLEANUP_TIMEOUT_S, check=False)


class TestRun:
    """One test run: its labels, its compose projects and its teardown.

    Use as a context manager; the teardown runs on success, on failure, on
    SIGINT/SIGTERM, and checks that nothing is left behind.
    """

    def __init__(self, name):
        self.run_id = "ehsct%d%s" % (os.getpid(), name.replace("-", "")[:12])
        self.host = socket.gethostname()
        self.projects = []  # (compose argv prefix, project name)
        self.dirs = []      # (host directory, image) removed at teardown
        self.deadline = None

    def labels(self):
        """--label arguments for docker run / network create / volume create."""
        out = []
        for key, value in ((LABEL_RUN, self.run_id), (LABEL_PID, str(os.getpid())),
                           (LABEL_HOST, self.host)):
            out += ["--label", "%s=%s" % (key, value)]
        return out

    def name(self, suffix):
        return "%s-%s" % (self.run_id, suffix)

    def add_project(self, compose_argv, project):
        self.projects.append((compose_argv, project))

    def add_dir(self, path, image):
        """A host directory the run's containers write (as root or uid 10001:
        a keystore), removed at teardown; through a container of image when
        this process may not remove it itself."""
        self.dirs.append((path, image))

    def __enter__(self):
        install_interrupt_handlers()
        self.sweep_stale()
        return self

    def __exit__(self, exc_type, exc, tb):
        left = self.teardown()
        if left and exc_type is None:
            raise Failure("teardown left objects behind: %s" % ", ".join(left))
        if left:
            log("teardown also left objects behind: %s" % ", ".join(left))
        return False

    def sweep_stale(self):
        """Removes objects of earlier runs on this host whose process is gone."""
        inspect = {"container": (["docker", "inspect"], ".Config.Labels"),
                   "network": (["docker", "network", "inspect"], ".Labels"),
                   "volume": (["docker", "volume", "inspect"], ".Labels")}
        for kind, (argv, labels) in inspect.items():
            fmt = '{{index %s "%s"}} {{index %s "%s"}}' % (labels, LABEL_PID, labels, LABEL_HOST)
            for oid in _ids(kind, LABEL_PID):
                res = run(argv + ["--format", fmt, oid], CLEANUP_TIMEOUT_S, check=False)
                parts = res.stdout.split()
                if len(parts) == 2 and parts[1] == self.host and parts[0].isdigit() \
                        and not _pid_alive(int(parts[0])):
                    log("sweeping %s %s of a dead run (pid %s)" % (kind, oid[:12], parts[0]))
                    _remove(kind, [oid])
            # compose objects carry the project name, which starts with the run id
            fmt = '{{index %s "com.docker.compose.project"}}' % labels
            for oid in _ids(kind, "com.docker.compose.project"):
                res = run(argv + ["--format", fmt, oid], CLEANUP_TIMEOUT_S, check=False)
                match = re.match(r"ehsct(\d+)", res.stdout.strip())
                if match and not _pid_alive(int(match.group(1))):
                    log("sweeping %s %s of a dead compose run (pid %s)"
                        % (kind, oid[:12], match.group(1)))
                    _remove(kind, [oid])

    def teardown(self):
        """compose down -v for every project, then a label sweep; returns leftovers."""
        for compose_argv, project in self.projects:
            run(compose_argv + ["-p", project, "down", "-v", "--remove-orphans",
                                "--timeout", "5"], CLEANUP_TIMEOUT_S, check=False)
        for path, image in self.dirs:
            _remove_dir(path, image, self.labels())
        filters = ["%s=%s" % (LABEL_RUN, self.run_id)]
        filters += ["com.docker.compose.project=%s" % p for _, p in self.projects]
        for kind in ("container", "network", "volume"):
            for flt in filters:
                _remove(kind, _ids(kind, flt))
        left = []
        for kind in ("container", "network", "volume"):
            for flt in filters:
                left += ["%s %s" % (kind, oid[:12]) for oid in _ids(kind, flt)]
        left += ["directory %s" % p for p, _ in self.dirs if os.path.lexists(p)]
        return left


def _remove_dir(path, image, labels):
    if not os.path.lexists(path):
        return
    shutil.rmtree(path, ignore_errors=True)
    if os.path.lexists(path):
        parent, name = os.path.split(os.path.abspath(path))
        run(["docker", "run", "--rm", "--user", "0:0", "--network", "none"] + labels
            + ["-v", "%s:/parent" % parent, image, "rm", "-rf", "/parent/" + name],
            CLEANUP_TIMEOUT_S, check=False)


def _raise_interrupt(signum, _frame):
    raise KeyboardInterrupt("signal %d" % signum)


def install_interrupt_handlers():
    """SIGTERM and SIGINT unwind the stack, so every teardown and the kill of
    a running docker command (subprocess.run does it) still happen."""
    signal.signal(signal.SIGTERM, _raise_interrupt)
    signal.signal(signal.SIGINT, _raise_interrupt)


def main(tests, argv):
    """Runs the test named argv[0] (a function of args) and maps the outcome to
    the exit codes ctest reads: 0 pass, 1 fail, 77 skipped."""
    import argparse
    parser = argparse.ArgumentParser(description="EHS Rig containerised tests")
    parser.add_argument("test", choices=sorted(tests))
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--image", default="ehs-rig:ctest")
    parser.add_argument("--log-dir", default=".")
    parser.add_argument("--expect", action="append", default=[],
                        help="a program the image must ship (repeatable)")
    parser.add_argument("--intruder", help="security-intruder binary of this build (a rogue)")
    parser.add_argument("--build-timeout", type=int,
                        default=int(os.environ.get("EHS_CONTAINER_BUILD_TIMEOUT", "1500")))
    args = parser.parse_args(argv)
    install_interrupt_handlers()
    start = time.monotonic()
    try:
        tests[args.test](args)
    except Skip as why:
        log("SKIPPED: %s" % why)
        return SKIP_CODE
    except Failure as what:
        log("FAILED: %s" % what)
        return 1
    except KeyboardInterrupt as sig:
        log("FAILED: interrupted (%s); cleaned up" % sig)
        return 1
    log("PASSED: %s in %.1fs" % (args.test, time.monotonic() - start))
    return 0


if __name__ == "__main__":
    sys.exit("import this module; run container_test.py")
