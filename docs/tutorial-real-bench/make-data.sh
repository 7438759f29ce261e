#!/bin/sh
# How bench/*.csv were made: each wrist's answer config (the physics the drawings lack:
# the fiber law, the stock's plateaus and friction, rest angles) synthesized as a bench
# records it: loading only, 5 trials, each at its own tensions (4 % jitter), angles only
# (every notch and the total, 0.5° noise, read to 0.1°; tension to 1 mN), notch columns
# from the base. Run from this folder; `sidenotch` on the PATH.
set -e
make() { # name, largest tension [N], step [N], seed
    sidenotch synth --config "answer/$1.toml" --forces "0:$2:$3" --trials 5 --jitter 0.04 \
        --angles-only --per-notch --noise-deg 0.5 --round-n 0.001 --round-deg 0.1 \
        --seed "$4" --layout wide --notch-order base-first --out "bench/$1.csv" --force
}
make wrist-a 2.0 0.125 2026
make wrist-b 1.15 0.072 2027
make wrist-c 2.55 0.16 2028
make wrist-d 1.5 0.094 2029
