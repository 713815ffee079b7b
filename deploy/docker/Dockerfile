# keyray in a container for Kubernetes or any farm: built on Debian 12, shipped with the runtime
# libraries only (no compilers, no -dev packages).
#   docker build -f deploy/docker/Dockerfile -t keyray .
FROM debian:12 AS build
RUN apt-get update && apt-get install -y --no-install-recommends \
        build-essential cmake pkg-config libembree-dev libtbb-dev libopenimageio-dev libglm-dev \
        libyaml-cpp-dev libcli11-dev libtinyobjloader-dev libtinygltf-dev libassimp-dev \
    && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DKEYRAY_BUILD_TESTS=OFF -DKEYRAY_BUILD_BENCHMARKS=OFF \
    && cmake --build /build -j"$(nproc)" --target keyray \
    && install -m 755 /build/keyray /usr/local/bin/keyray

FROM debian:12
RUN apt-get update && apt-get install -y --no-install-recommends \
        libembree3-3 libtbb12 libopenimageio2.4 libyaml-cpp0.7 libtinyobjloader2rc10 libtinygltf2d libassimp5 ffmpeg fonts-dejavu-core \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /usr/local/bin/keyray /usr/local/bin/keyray
# Frames are written by the user the pod runs as; run unprivileged
RUN useradd --create-home --uid 1000 keyray
USER keyray
ENTRYPOINT ["/usr/local/bin/keyray"]
CMD ["--help"]
