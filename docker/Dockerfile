# gaussrxd in a container. Build from the repository root:
#
#   docker build -f docker/Dockerfile -t gaussrxd .              # the daemon (last stage)
#   docker build -f docker/Dockerfile --target lb -t gaussrx-lb .  # nginx for compose.yaml
#
# `make deploy-test` (tests/deploy/run.sh) reads this file: it runs the RUN
# lines of the build stage in a fresh clone with a fresh PREFIX, checks that
# every `COPY --from=build` source of the runtime stage was installed there,
# that the runtime stage's packages own the libraries the daemon needs, and
# runs the HEALTHCHECK command against the installed daemon. Keep the build
# stage's RUN lines plain shell (no heredocs).

# Where the build stage installs; the runtime stage copies from there.
ARG PREFIX=/opt/gaussrx

# ---------------------------------------------------------------- build
# The same commands as a user on Debian: make deps, make, make install.
FROM debian:bookworm-slim AS build
ARG PREFIX
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends make
WORKDIR /src
COPY . .
RUN make deps
RUN make -j"$(nproc)"
RUN make install PREFIX="$PREFIX"

# ---------------------------------------------------------------- lb
# nginx from Debian (the same package `make deploy-test` runs) with
# docker/nginx.conf, in front of the replicas of compose.yaml.
FROM debian:bookworm-slim AS lb
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nginx \
 && rm -rf /var/lib/apt/lists/*
COPY docker/nginx.conf /etc/nginx/nginx.conf
EXPOSE 8080
STOPSIGNAL SIGQUIT
CMD ["nginx", "-g", "daemon off;"]

# ---------------------------------------------------------------- runtime
# Only the daemon, the packages of the shared libraries it links
# (libmicrohttpd.so.12, liblapacke.so.3, libjansson.so.4; liblapacke brings
# reference BLAS/LAPACK: libblas3, liblapack3, libtmglib3) and the schemas.
FROM debian:bookworm-slim AS runtime
ARG PREFIX
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libjansson4 libmicrohttpd12 liblapacke libblas3 liblapack3 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin gaussrx
COPY --from=build ${PREFIX}/bin/gaussrxd /usr/local/bin/gaussrxd
COPY --from=build ${PREFIX}/share/gaussrx/schemas /usr/local/share/gaussrx/schemas
# Configuration is the environment: every flag has a GAUSSRX_* variable
# (gaussrxd --help). Inside the container it listens on all addresses, and
# a stop finishes within docker stop's default 10 s grace period.
ENV GAUSSRX_LISTEN=0.0.0.0 \
    GAUSSRX_PORT=8080 \
    GAUSSRX_LOG_FORMAT=json \
    GAUSSRX_SHUTDOWN_TIMEOUT=8
# Numeric, so that an orchestrator can tell it is not root (runAsNonRoot).
USER 10001:10001
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD gaussrxd --health-check "http://127.0.0.1:${GAUSSRX_PORT:-8080}/healthz"
# SIGTERM (docker stop): stop accepting, finish in-flight requests
# (GAUSSRX_SHUTDOWN_TIMEOUT, below the stop grace period), exit 0.
ENTRYPOINT ["gaussrxd"]
