# EHS Rig: one image for every process of the rig (docs/containers.md).
#
#   docker build --force-rm -f docker/Dockerfile -t ehs-rig:latest .   (from the repository root)
#
# A standard Dockerfile: online it pulls debian:bookworm(-slim); offline (no
# registry, air-gapped plant networks) run scripts/build-base-image.sh once,
# which builds those two tags locally from Debian packages.

# ---- build: the same toolchain and libraries as a developer machine --------
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
# The package list lives in one place: scripts/setup.sh. Copied alone first so
# this layer stays cached until the list changes.
COPY scripts/setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh && rm -rf /var/lib/apt/lists/*

COPY . /src
# Two cores by default: the build must not starve a shared machine.
ARG EHS_JOBS=2
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DEHS_BUILD_TESTS=OFF -DEHS_BUILD_BENCH=OFF -DCMAKE_INSTALL_PREFIX=/opt/ehs \
 && cmake --build /build -j "$EHS_JOBS" \
 && cmake --install /build --strip \
 && sh /src/docker/collect-binaries.sh /build /opt/ehs/bin \
 && if [ ! -d /opt/ehs/share/ehs/configs ]; then \
      mkdir -p /opt/ehs/share/ehs && cp -r /src/configs /opt/ehs/share/ehs/configs; \
    fi

# ---- runtime: only the shared libraries the binaries load -------------------
FROM debian:bookworm-slim
ENV DEBIAN_FRONTEND=noninteractive
# Fast DDS 2.9 pulls libfastcdr1, libfoonathan-memory, libtinyxml2-9, libssl3;
# spdlog is built against the shared libfmt9; protobuf is protobuf 3.21.
# openssl: the binary ehs-pki runs (the compose rig's keystore step,
# docs/security.md).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libprotobuf32 libspdlog1.10 libfmt9 libtinyxml2-9 libzstd1 \
      openssl \
 && rm -rf /var/lib/apt/lists/*

# The discovery server of fastdds-tools is one binary on libfastrtps; copying it
# avoids the python3 that the fastdds-tools package would bring in.
COPY --from=build /usr/bin/fast-discovery-server /usr/local/bin/fast-discovery-server
COPY --from=build /opt/ehs /opt/ehs

# Fail the build, not the deployment, when a runtime library is missing.
RUN missing="$(ldd /opt/ehs/bin/* /usr/local/bin/fast-discovery-server | grep 'not found' || true)"; \
    if [ -n "$missing" ]; then echo "missing runtime libraries:"; echo "$missing"; exit 1; fi

# Fixed ids so files the rig writes have a known owner on every host. A named
# volume mounted on recordings/ starts owned by ehs (Docker copies the owner of
# the mount point), so the recorder can write to it without root.
RUN groupadd --gid 10001 ehs \
 && useradd --uid 10001 --gid 10001 --no-log-init --create-home --home-dir /var/lib/ehs \
      --shell /usr/sbin/nologin ehs \
 && install -d -o ehs -g ehs /var/lib/ehs/recordings
ENV PATH=/opt/ehs/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    EHS_CONFIG_DIR=/opt/ehs/share/ehs/configs
USER ehs
WORKDIR /var/lib/ehs
