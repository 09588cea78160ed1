# adccd on Debian 12, built with the project's own install script (scripts/install-deps.sh),
# so the image and a bare machine cannot drift apart.
#   docker build -f docker/Dockerfile -t adcc .
#   docker run --rm adcc                                  # the quick-start demo
#   docker run --rm --network host adcc adccd --preload builtin:demo   # a daemon (loopback only)
#   docker compose -f docker/compose.yaml up              # a daemon, two replicas and a load client
# Not exercised here: the reference machines have no Docker engine (only the client).
FROM debian:bookworm
WORKDIR /adcc
COPY . .
RUN scripts/install-deps.sh && scripts/build.sh > /tmp/build.log 2>&1 || (tail -50 /tmp/build.log; exit 1)
RUN ln -s /adcc/build/server/adccd /usr/local/bin/adccd && ln -s /adcc/build/cli/adcc /usr/local/bin/adcc
CMD ["scripts/demo.sh"]
