#!/usr/bin/env bash
# 64x64 tiles in 16 shares on every core of this machine; then merge and verify (README.md).
set -euo pipefail
parallel --will-cite --halt now,fail=1 \
  landform tiles --range 0..64,0..64 --erosion --part {}/16 --out world.part{} ::: $(seq 0 15)
