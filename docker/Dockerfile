# adcc on Debian 12, built from the project's own install script.
#   docker build -f docker/Dockerfile -t adcc .
#   docker run --rm adcc                 # the quick-start demo
#   docker run --rm adcc scripts/test.sh # the test suite
# (Not exercised by CI: the reference machines have no Docker engine.)
FROM debian:bookworm
WORKDIR /adcc
COPY . .
RUN scripts/install-deps.sh && scripts/build.sh > /tmp/build.log 2>&1 || (tail -50 /tmp/build.log; exit 1)
CMD ["scripts/demo.sh"]
