# A daemon, two replicas and a load client on the project's bridge network; tested by
# scripts/container-test.sh (podman-compose 1.0.3 from Debian, or docker compose):
#   ADCC_IMAGE=adcc docker compose -f docker/compose.yaml up --abort-on-container-exit --exit-code-from load
# Discovery: multicast on the compose network (Cyclone's SPDP on eth0; a Linux bridge with no
# IGMP querier floods multicast to every port), so no process needs the name of a container
# that starts later (unicast --peer names are resolved once, at start). Another replica is one
# more service like replica2, with the load client's --servers raised by one.
# Scenes: every daemon's /dev/shm is one tmpfs volume (mode 1777; the daemons run as uid 10001),
# so the replicas attach the segment adccd compiled (log event scene_attached) instead of
# compiling their own. podman-compose 1.0.3 ignores a volume's driver_opts and nocopy:
# container-test.sh creates the volume itself first and mounts it once (podman gives a new
# volume the owner and mode of the image's /dev/shm at its first mount, and only then).
x-adccd: &adccd
  image: ${ADCC_IMAGE:-adcc}
  build: {context: .., dockerfile: docker/Dockerfile}
  command: >
    adccd --domain 42 --interface eth0 --multicast --preload builtin:fig11c --threads 2
  volumes:
    # nocopy: the image's /dev/shm (root, 0755) must not be copied over the volume's mode 1777.
    - {type: volume, source: scenes, target: /dev/shm, volume: {nocopy: true}}
  healthcheck:
    # The local daemon only: with the interface's name and no --peer, the client's first
    # contact goes to 127.0.0.1, i.e. this container. Exit 1 when it does not answer.
    test: ["CMD", "adcc", "status", "--domain", "42", "--interface", "eth0", "--connect-timeout", "5"]
    interval: 5s
    timeout: 10s
    retries: 10
    start_period: 5s
services:
  adccd: *adccd
  replica1: &replica
    <<: *adccd
    depends_on:
      adccd: {condition: service_healthy}  # it compiles the scene first; replicas attach it
  replica2: *replica
  load:
    image: ${ADCC_IMAGE:-adcc}
    depends_on:
      adccd: {condition: service_healthy}
      replica1: {condition: service_healthy}
      replica2: {condition: service_healthy}
    # 2,000 random motions of fig11c, spread over the daemons (--servers 3: wait until all three
    # answer; the wait bounds a compose without readiness conditions too). Prints the summary
    # line: counts per verdict and the servers that answered.
    command:
      - sh
      - -c
      - >-
        adcc submit --domain 42 --interface eth0 --multicast --servers 3 --connect-timeout 120
        --scene builtin:fig11c --random 2000 --seed 1 > /tmp/load.txt && tail -n 1 /tmp/load.txt
volumes:
  scenes:
    driver_opts: {type: tmpfs, device: tmpfs, o: "size=1g,mode=1777"}
