#!/usr/bin/env bash
# The compose rig's one-shot keystore step (service `keystore` of
# docker/compose.yml and docker/compose.discovery-server.yml; docs/containers.md).
#
#   keystore-init.sh KEYSTORE IDENTITY:ROLE ...
#
# Makes the rig's keystore in KEYSTORE with scripts/ehs-pki when it is missing
# (CA, then each IDENTITY of role ROLE not issued yet), then writes, for each
# IDENTITY, KEYSTORE/deploy/IDENTITY/: a keystore holding only what that one
# process needs (ca/ca.pem, governance/*.p7s, permissions.p7s and
# identities/IDENTITY/), which its container mounts read-only. So no container
# ever sees the CA key or another role's key. The deploy copies are refreshed
# on every run (a new identity re-signs permissions.p7s).
#
# Runs as root in the container (the bind directory may belong to anyone); the
# deploy copies are owned by the image's user (uid 10001), keys 0600; the CA
# and the master keystore stay root's.
set -euo pipefail
umask 077

readonly SERVICE_UID=10001   # docker/Dockerfile: user ehs
die() { echo "keystore-init: $*" >&2; exit 2; }

[[ $# -ge 2 ]] || die "usage: keystore-init.sh KEYSTORE IDENTITY:ROLE ..."
ks="$1"
shift
[[ -d "$ks" ]] || die "$ks is not a directory (the keystore mount)"

if [[ ! -e "$ks/ca/ca.pem" ]]; then
  ehs-pki --keystore "$ks" init
fi
for spec in "$@"; do
  name="${spec%%:*}"
  role="${spec#*:}"
  [[ -n "$name" && -n "$role" && "$spec" == *:* ]] || die "\"$spec\": expected IDENTITY:ROLE"
  if [[ ! -e "$ks/identities/$name/cert.pem" ]]; then
    [[ -e "$ks/ca/ca.key" ]] || die "$ks/identities/$name missing and no CA key here to issue it (ca/ca.key): issue it on the CA host"
    ehs-pki --keystore "$ks" issue "$role" "$name"
  fi
done

for spec in "$@"; do
  name="${spec%%:*}"
  d="$ks/deploy/$name"
  # Rebuilt in place: a running container keeps its bind mount of $d.
  mkdir -p "$d/ca" "$d/governance" "$d/identities/$name"
  find "$d" -mindepth 1 -type f -delete
  find "$d/identities" -mindepth 1 -maxdepth 1 ! -name "$name" -exec rm -rf {} +
  install -m 0644 "$ks/ca/ca.pem" "$d/ca/ca.pem"
  install -m 0644 "$ks"/governance/*.p7s "$d/governance/"
  install -m 0644 "$ks/permissions.p7s" "$d/permissions.p7s"
  install -m 0644 "$ks/identities/$name/cert.pem" "$d/identities/$name/cert.pem"
  install -m 0600 "$ks/identities/$name/key.pem" "$d/identities/$name/key.pem"
  chown -R "$SERVICE_UID:$SERVICE_UID" "$d"
  chmod 0755 "$d" "$d/ca" "$d/governance" "$d/identities" "$d/identities/$name"
done
chmod 0755 "$ks" "$ks/deploy"
ehs-pki --keystore "$ks" list
echo "keystore-init: one read-only keystore per container in $ks/deploy/: $(cd "$ks/deploy" && echo *)"
