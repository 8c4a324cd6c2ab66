# The three processes as separate services talking over tcp. CASE is a path under ./cases.
# Usage: CASE=archimedes_standin.case docker compose -f docker/compose.yaml up
x-solver: &solver
  image: mpsfem:latest
  volumes:
    - ../cases:/work/cases:ro
    - ../out:/work/out
  depends_on: [coupler]
services:
  coupler:
    image: mpsfem:latest
    volumes:
      - ../cases:/work/cases:ro
      - ../out:/work/out
    command: ["coupler", "--case", "/work/cases/${CASE}", "--output", "/work/out", "--endpoint", "tcp://0.0.0.0:5555"]
  fluid:
    <<: *solver
    command: ["sh", "-c", "exec $$(coupler --case /work/cases/${CASE} --print participants | cut -d' ' -f1) --case /work/cases/${CASE} --output /work/out --endpoint tcp://coupler:5555"]
  structure:
    <<: *solver
    command: ["sh", "-c", "exec $$(coupler --case /work/cases/${CASE} --print participants | cut -d' ' -f2) --case /work/cases/${CASE} --output /work/out --endpoint tcp://coupler:5555"]
