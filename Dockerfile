# QuadSAG on Debian bookworm.
#   docker build -t quadsag .                 # builds and runs the whole test suite
#   docker run --rm -it quadsag               # runs the demo
# The only install path is tools/install-deps.sh, as on a workstation and in CI.

FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/quadsag
COPY tools/install-deps.sh tools/install-deps.sh
RUN tools/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# A container already has its own network namespace; tools/isolated says so and keeps ttl=0.
RUN QUADSAG_WERROR=ON tools/sag test

FROM debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/quadsag
COPY tools/install-deps.sh tools/install-deps.sh
RUN tools/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/quadsag /opt/quadsag
CMD ["tools/sag", "demo"]
