# adcc in an image a user would ship: a build stage that runs the project's own install and build
# scripts (so the image and a bare machine cannot drift apart) and a slim runtime stage with only
# the shared libraries adccd and adcc load, the two executables, the demo, and a non-root user.
#   docker build -f docker/Dockerfile -t adcc .              # --build-arg ADCC_TESTS=1 runs ctest
#   docker run --rm adcc                                     # the quick-start demo (installed binaries)
#   docker run --rm --shm-size 1g adcc adccd --preload builtin:demo   # a daemon (loopback only)
#   docker compose -f docker/compose.yaml up                 # a daemon, two replicas, a load client
# Exercised by scripts/container-test.sh (podman 4.3 from Debian, or docker), which builds this
# image, runs the demo and the compose file and checks their output. Measured on the shared
# 2-core reference machine (docs/deployment.md): 142 MB; first build 36 min, a rebuild after a
# source change under 1 min (the ccache mount); a daemon answers 2.3 s after `run`.
ARG BASE=debian:bookworm-slim

FROM ${BASE} AS build
# The slow layers first: the Debian packages (install-deps.sh alone), then the sources.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh && apt-get install -y -qq --no-install-recommends ccache > /dev/null
WORKDIR /src
COPY . .
# 1 = build the GoogleTest suite too and pass it (ctest) before the runtime stage is made.
ARG ADCC_TESTS=0
# ccache in a build cache mount: a rebuild after a small change recompiles only what changed.
RUN --mount=type=cache,target=/ccache \
    export CCACHE_DIR=/ccache CCACHE_BASEDIR=/src; \
    tests=OFF; [ "$ADCC_TESTS" = 1 ] && tests=ON; \
    ADCC_BUILD_DIR=/src/build scripts/build.sh -DADCC_BUILD_TESTS=$tests -DADCC_BENCH=OFF \
      -DADCC_BUILD_EXAMPLES=OFF -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
      > /tmp/build.log 2>&1 || { tail -60 /tmp/build.log; exit 1; }; \
    if [ "$ADCC_TESTS" = 1 ]; then ctest --test-dir build -j2 --output-on-failure --timeout 900 || exit 1; fi
# What the runtime stage takes: the stripped executables (adccd with its compile worker beside
# it, where adccd looks for it), the demo, and the Debian packages that
# own the shared libraries the executables load (asked of ldd and dpkg, so that the list follows
# the build instead of being kept by hand).
RUN mkdir -p /out/bin && install -s build/server/adccd build/server/adcc-compile-worker build/cli/adcc /out/bin/ && \
    install -m 755 scripts/demo.sh /out/bin/adcc-demo && \
    ldd /out/bin/adccd /out/bin/adcc-compile-worker /out/bin/adcc | awk '/=> \//{print $3}' | sort -u | \
      while read -r lib; do dpkg -S "$lib" 2> /dev/null || dpkg -S "$(readlink -f "$lib")"; done | \
      cut -d: -f1 | sort -u > /out/runtime-packages && \
    echo "runtime packages: $(tr '\n' ' ' < /out/runtime-packages)"

FROM ${BASE}
# Like Debian's slim images: no documentation, manual pages or translations from the packages.
RUN printf '%s\n' 'path-exclude /usr/share/doc/*' 'path-include /usr/share/doc/*/copyright' \
      'path-exclude /usr/share/man/*' 'path-exclude /usr/share/info/*' 'path-exclude /usr/share/locale/*' \
      > /etc/dpkg/dpkg.cfg.d/adcc-slim
COPY --from=build /out/runtime-packages /tmp/runtime-packages
# python3-minimal + libpython3.11-stdlib: the demo's JSON checks (json is not in -minimal).
RUN apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages) python3-minimal libpython3.11-stdlib > /dev/null && \
    apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /var/log/* /tmp/runtime-packages && \
    useradd --uid 10001 --create-home --shell /bin/sh adcc
COPY --from=build /out/bin/ /usr/local/bin/
USER adcc
WORKDIR /home/adcc
# The demo uses the installed executables instead of building (scripts/demo.sh).
ENV ADCC_BIN=/usr/local/bin/adcc ADCCD_BIN=/usr/local/bin/adccd ADCC_DEMO_DIR=/tmp/adcc-demo
CMD ["adcc-demo"]
