# The three processes as separate services talking over tcp, each link CURVE-authenticated and
# encrypted with the run's keys, handed to each service as secrets: the coupler gets its own pair
# and the participants' public keys, each participant its own pair and the coupler's public key
# (docs/protocol.md, "Security"). CASE is a path under ./cases.
# Usage, from the repository root:
#   build/bin/coupler --make-keys keys        # or: podman run ... coupler --make-keys /keys
#   CASE=archimedes_standin.case docker compose -f docker/compose.yaml up
x-solver: &solver
  image: mpsfem:latest
  volumes:
    - ../cases:/work/cases:ro
    - ../out:/work/out
  depends_on: [coupler]
secrets:
  coupler.public: {file: ../keys/coupler.public}
  coupler.secret: {file: ../keys/coupler.secret}
  fluid.public: {file: ../keys/fluid.public}
  fluid.secret: {file: ../keys/fluid.secret}
  structure.public: {file: ../keys/structure.public}
  structure.secret: {file: ../keys/structure.secret}
services:
  coupler:
    image: mpsfem:latest
    volumes:
      - ../cases:/work/cases:ro
      - ../out:/work/out
    secrets: [coupler.public, coupler.secret, fluid.public, structure.public]
    command: ["coupler", "--case", "/work/cases/${CASE}", "--output", "/work/out",
              "--endpoint", "tcp://0.0.0.0:5555", "--keys", "/run/secrets"]
  fluid:
    <<: *solver
    secrets: [coupler.public, fluid.public, fluid.secret]
    command: ["sh", "-c", "exec $$(coupler --case /work/cases/${CASE} --print participants | cut -d' ' -f1) --case /work/cases/${CASE} --output /work/out --endpoint tcp://coupler:5555 --keys /run/secrets"]
  structure:
    <<: *solver
    secrets: [coupler.public, structure.public, structure.secret]
    command: ["sh", "-c", "exec $$(coupler --case /work/cases/${CASE} --print participants | cut -d' ' -f2) --case /work/cases/${CASE} --output /work/out --endpoint tcp://coupler:5555 --keys /run/secrets"]
