# A daemon, two replicas and a load client on one bridge network. DDS discovery between the
# containers uses unicast peers by service name (no multicast on Docker bridges by default).
# Not exercised here (no Docker engine on the reference machines); the image is docker/Dockerfile.
x-adccd: &adccd
  image: adcc
  build: {context: .., dockerfile: docker/Dockerfile}
  shm_size: 1gb          # compiled scenes live in /dev/shm
  command: >
    adccd --domain 42 --interface eth0 --peer adccd --peer replica1 --peer replica2 --peer load
          --preload builtin:fig11c --threads 2
services:
  adccd: *adccd
  replica1: *adccd
  replica2: *adccd
  load:
    image: adcc
    depends_on: [adccd, replica1, replica2]
    command: >
      adcc submit --domain 42 --interface eth0 --scene builtin:fig11c --random 2000 --seed 1 --json
