# N gaussrxd replicas behind nginx. From this directory:
#
#   docker compose up -d --build                         # 3 replicas, nginx on :8080
#   GAUSSRX_REPLICAS=4 docker compose up -d              # or: --scale gaussrxd=4
#   docker compose exec lb nginx -s reload               # after scaling: nginx re-resolves
#   curl -s -H 'Content-Type: application/json' \
#        --data-binary @../examples/soyuz.json localhost:8080/v1/solve
#
# The replicas publish no port: only nginx is reachable from the host.
name: gaussrx

services:
  gaussrxd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: runtime
    image: gaussrxd:0.1.0
    environment:
      # The image's defaults are GAUSSRX_LISTEN=0.0.0.0, GAUSSRX_PORT=8080
      # (nginx.conf and the HEALTHCHECK use it), GAUSSRX_LOG_FORMAT=json,
      # GAUSSRX_SHUTDOWN_TIMEOUT=8.
      # gaussrxd counts the host's online CPUs, not a container CPU limit:
      # set the threads to the CPUs each replica may use.
      GAUSSRX_THREADS: ${GAUSSRX_THREADS:-2}
      GAUSSRX_MAX_BODY: 64m                 # = client_max_body_size in nginx.conf
      GAUSSRX_TIMEOUT: "30"                 # > nginx's upstream keepalive_timeout (20s)
      GAUSSRX_SHUTDOWN_TIMEOUT: "8"         # < stop_grace_period
    deploy:
      replicas: ${GAUSSRX_REPLICAS:-3}
    stop_grace_period: 10s
    restart: unless-stopped
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]
    expose: ["8080"]

  lb:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: lb
    image: gaussrx-lb:0.1.0
    ports:
      - "${GAUSSRX_LB_PORT:-8080}:8080"
    depends_on:
      gaussrxd:
        condition: service_healthy
    restart: unless-stopped
