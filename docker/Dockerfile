# Build stage runs the whole test suite; the runtime stage carries only the executables.
ARG BASE=debian:bookworm-slim
FROM ${BASE} AS build
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends sudo ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . /src
# The repository stands alone: its reference data are in docs/reference.
RUN scripts/install-deps && MPSFEM_BUILD_DIR=/src/build scripts/test

FROM ${BASE} AS runtime
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      libzmq5 libprotobuf32 libhdf5-103-1 libcholmod3 libgomp1 libgmsh4.8 \
      python3 python3-zmq python3-protobuf && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/bin/ /opt/mpsfem/bin/
COPY --from=build /src/cases/ /opt/mpsfem/cases/
# bin/python_structure runs the Python participant with the build's generated protocol classes,
# by the absolute paths it was configured with.
COPY --from=build /src/build/python/ /src/build/python/
COPY --from=build /src/examples/ /src/examples/
ENV PATH=/opt/mpsfem/bin:$PATH
WORKDIR /work
