#!/usr/bin/env bash
# Builds the Debian bookworm base images from Debian packages (debootstrap +
# docker import) and tags them debian:bookworm and debian:bookworm-slim, so the
# unchanged docker/Dockerfile builds where no registry can be reached (this
# machine, air-gapped plant networks) exactly as it does online.
#
# The images follow what the official ones do (debuerreotype): a minbase
# rootfs with the Docker apt/dpkg tweaks; -slim also drops docs, man pages and
# locales. apt inside them uses the same Debian mirror as this host (its deb822
# or one-line Debian sources for bookworm), plus any apt proxy / validity
# settings this host has, so `apt-get install` in `docker build` works here.
#
# Usage: scripts/build-base-image.sh [--force] [--mirror URL]
#                                    [--security-mirror URL] [--no-check]
#   --force            rebuild even if both tags exist
#   --mirror URL       Debian mirror (default: the host's, else deb.debian.org)
#   --security-mirror  security mirror (default: the host's, else
#                      deb.debian.org/debian-security)
#   --no-check         skip the apt-get update check inside a container
# Environment: EHS_BASE_TIMEOUT (seconds for debootstrap, default 1200),
#              EHS_BASE_WORKDIR (parent of the scratch dir, default /var/tmp).
# Needs root, debootstrap (scripts/setup.sh installs it) and a Docker engine.
set -euo pipefail

readonly SUITE=bookworm
readonly TAG_FULL="debian:${SUITE}"
readonly TAG_SLIM="debian:${SUITE}-slim"
readonly KEYRING=/usr/share/keyrings/debian-archive-keyring.gpg
readonly DEBOOTSTRAP_TIMEOUT="${EHS_BASE_TIMEOUT:-1200}"
readonly DOCKER_TIMEOUT=600   # import of a ~150 MB tar, generous on slow disks
readonly CHECK_TIMEOUT=180    # apt-get update inside a container
readonly PATH_ENV="PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"

force=0
check=1
mirror=""
security_mirror=""

die() { echo "build-base-image: error: $*" >&2; exit 1; }
log() { echo "build-base-image: $*"; }

while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    --no-check) check=0 ;;
    --mirror) [ $# -ge 2 ] || die "--mirror needs a URL"; mirror="$2"; shift ;;
    --security-mirror) [ $# -ge 2 ] || die "--security-mirror needs a URL"
                       security_mirror="$2"; shift ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (try --help)" ;;
  esac
  shift
done

[ "$(id -u)" -eq 0 ] || die "run as root (debootstrap needs it)"
command -v debootstrap >/dev/null || die "debootstrap missing: run 'bash scripts/setup.sh'"
command -v docker >/dev/null || die "docker CLI missing"
timeout 30 docker info >/dev/null 2>&1 || die "no Docker engine reachable (docker info failed)"
[ -r "$KEYRING" ] || die "$KEYRING missing (package debian-archive-keyring)"

tag_exists() { docker image inspect "$1" >/dev/null 2>&1; }

if [ "$force" -eq 0 ] && tag_exists "$TAG_FULL" && tag_exists "$TAG_SLIM"; then
  log "$TAG_FULL and $TAG_SLIM exist; nothing to do (--force rebuilds)"
  exit 0
fi

# --- host apt configuration -------------------------------------------------
# deb822 stanzas of the host's Debian sources for this suite (URIs ending in
# /debian or /debian-security), so the image uses the same (possibly local or
# snapshot) mirror. Falls back to deb.debian.org when the host has none.
host_sources() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -r "$f" ] || continue
    awk -v suite="$SUITE" '
      function flush() {
        if (stanza != "" && uris ~ /\/debian(-security)?\/?( |$)/ && suites ~ suite)
          printf "%s\n", stanza
        stanza = ""; uris = ""; suites = ""
      }
      /^[[:space:]]*$/ { flush(); next }
      /^[[:space:]]*#/ { next }
      { stanza = stanza $0 "\n" }
      /^URIs:/   { uris = $0 }
      /^Suites:/ { suites = $0 }
      END { flush() }' "$f"
  done
}

host_mirror() {   # $1 = debian | debian-security
  local want="$1" line
  line="$(host_sources | awk -v w="$want" '
    /^URIs:/ { for (i = 2; i <= NF; i++) { u = $i; sub(/\/$/, "", u)
                 n = split(u, p, "/"); if (p[n] == w) { print u; exit } } }')"
  if [ -z "$line" ]; then
    # one-line format: deb [opts] URI SUITE COMPONENTS
    line="$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
      awk -v w="$want" -v s="$SUITE" '$1 == "deb" {
        for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) { u = $i; sub(/\/$/, "", u)
          n = split(u, p, "/"); if (p[n] == w && $(i+1) ~ "^" s) { print u; exit } } }')"
  fi
  echo "$line"
}

[ -n "$mirror" ] || mirror="$(host_mirror debian)"
[ -n "$mirror" ] || mirror="http://deb.debian.org/debian"
[ -n "$security_mirror" ] || security_mirror="$(host_mirror debian-security)"
[ -n "$security_mirror" ] || security_mirror="http://deb.debian.org/debian-security"

# Settings the host needs to use its mirror: proxies, and the validity checks a
# snapshot mirror (old Release dates) has to switch off.
host_apt_settings() {
  cat /etc/apt/apt.conf /etc/apt/apt.conf.d/* 2>/dev/null |
    grep -E '^[[:space:]]*Acquire::([a-z]+::Proxy|Check-Valid-Until|Check-Date|Retries)' || true
}

log "mirror $mirror, security $security_mirror"

# --- scratch space and cleanup ----------------------------------------------
arch="$(dpkg --print-architecture)"
workdir="$(mktemp -d "${EHS_BASE_WORKDIR:-/var/tmp}/ehs-base.XXXXXX")"
rootfs="$workdir/rootfs"

unmount_under() {  # debootstrap may leave proc/sys/dev (bind) mounted on failure
  local m
  for m in $(awk -v d="$1" '$2 ~ "^" d "(/|$)" { print $2 }' /proc/mounts | sort -r); do
    umount -l "$m" 2>/dev/null || true
  done
}
cleanup() {
  unmount_under "$workdir"
  if awk -v d="$workdir" '$2 ~ "^" d "(/|$)" { found = 1 } END { exit !found }' /proc/mounts; then
    echo "build-base-image: warning: mounts remain under $workdir; not deleting it" >&2
  else
    rm -rf --one-file-system "$workdir"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

start=$(date +%s)

# --- rootfs -----------------------------------------------------------------
log "debootstrap --variant=minbase $SUITE ($arch), timeout ${DEBOOTSTRAP_TIMEOUT}s"
if ! timeout "$DEBOOTSTRAP_TIMEOUT" debootstrap --variant=minbase --arch="$arch" \
      --keyring="$KEYRING" "$SUITE" "$rootfs" "$mirror" >"$workdir/debootstrap.log" 2>&1; then
  tail -n 30 "$workdir/debootstrap.log" >&2
  [ -f "$rootfs/debootstrap/debootstrap.log" ] && tail -n 30 "$rootfs/debootstrap/debootstrap.log" >&2
  die "debootstrap failed or timed out (log above)"
fi
unmount_under "$rootfs"
log "debootstrap done in $(( $(date +%s) - start ))s"

# apt sources: the host's stanzas when it has them (keeps its Signed-By,
# components, snapshot comments), else the standard bookworm set.
rm -f "$rootfs/etc/apt/sources.list"
sources="$(host_sources)"
if [ -z "$sources" ]; then
  sources="Types: deb
URIs: $mirror
Suites: $SUITE $SUITE-updates
Components: main
Signed-By: $KEYRING

Types: deb
URIs: $security_mirror
Suites: $SUITE-security
Components: main
Signed-By: $KEYRING
"
fi
printf '%s' "$sources" >"$rootfs/etc/apt/sources.list.d/debian.sources"

settings="$(host_apt_settings)"
if [ -n "$settings" ]; then
  printf '// Copied from the build host so its Debian mirror works in containers.\n%s\n' \
    "$settings" >"$rootfs/etc/apt/apt.conf.d/99ehs-host-mirror"
fi

# The Docker tweaks of the official images (debuerreotype-minimizing-config).
cat >"$rootfs/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
echo 'Acquire::GzipIndexes "true";' >"$rootfs/etc/apt/apt.conf.d/docker-gzip-indexes"
echo 'Acquire::Languages "none";' >"$rootfs/etc/apt/apt.conf.d/docker-no-languages"
echo 'Apt::AutoRemove::SuggestsImportant "false";' >"$rootfs/etc/apt/apt.conf.d/docker-autoremove-suggests"
echo 'force-unsafe-io' >"$rootfs/etc/dpkg/dpkg.cfg.d/docker-apt-speedup"
printf '#!/bin/sh\n# no services start inside image builds\nexit 101\n' >"$rootfs/usr/sbin/policy-rc.d"
chmod 0755 "$rootfs/usr/sbin/policy-rc.d"

# Host-specific and runtime-provided files out; caches out.
rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin \
       "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/tmp/* "$rootfs"/var/tmp/* \
       "$rootfs/debootstrap"
rm -f "$rootfs/etc/hostname" "$rootfs/etc/resolv.conf" "$rootfs/etc/hosts"
: >"$rootfs/etc/machine-id"
find "$rootfs/var/log" -type f -exec truncate -s 0 {} +

import_rootfs() {  # $1 = tag, $2 = description
  log "importing $1"
  tar --numeric-owner --one-file-system -C "$rootfs" -cf "$workdir/rootfs.tar" .
  timeout "$DOCKER_TIMEOUT" docker import \
    --change 'CMD ["bash"]' --change "ENV $PATH_ENV" \
    --change "LABEL org.opencontainers.image.description=\"$2\"" \
    --change "LABEL org.opencontainers.image.source=\"debootstrap $SUITE from $mirror\"" \
    --message "scripts/build-base-image.sh: $2" \
    "$workdir/rootfs.tar" "$1" >/dev/null
  rm -f "$workdir/rootfs.tar"
}

import_rootfs "$TAG_FULL" "Debian $SUITE minbase built offline by debootstrap"

# --- slim: what debuerreotype-slimify drops ----------------------------------
cat >"$rootfs/etc/dpkg/dpkg.cfg.d/docker" <<'EOF'
# Slim image: no documentation, man pages or translations (copyrights stay).
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/locale/*
path-exclude /usr/share/man/*
EOF
find "$rootfs/usr/share/doc" -mindepth 1 ! -type d ! -name copyright -delete
find "$rootfs/usr/share/doc" -mindepth 1 -type d -empty -delete
rm -rf "$rootfs"/usr/share/groff/* "$rootfs"/usr/share/info/* "$rootfs"/usr/share/linda/* \
       "$rootfs"/usr/share/lintian/* "$rootfs"/usr/share/locale/* "$rootfs"/usr/share/man/*

import_rootfs "$TAG_SLIM" "Debian $SUITE minbase (slim) built offline by debootstrap"

log "images built in $(( $(date +%s) - start ))s"
docker image ls --format '  {{.Repository}}:{{.Tag}}  {{.Size}}' debian

# --- can a container reach the mirror? ----------------------------------------
if [ "$check" -eq 1 ]; then
  if timeout "$CHECK_TIMEOUT" docker run --rm "$TAG_SLIM" apt-get update -qq >/dev/null 2>&1; then
    log "check: apt-get update works in a container on the default bridge"
  elif timeout "$CHECK_TIMEOUT" docker run --rm --network host "$TAG_SLIM" apt-get update -qq >/dev/null 2>&1; then
    log "check: apt-get update works only with --network host:"
    log "       build with 'docker build --network host ...'"
  else
    die "apt-get update fails inside a container (bridge and host network); images are built but docker build will not find packages"
  fi
fi
