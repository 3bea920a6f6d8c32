#!/usr/bin/env bash
# Peer comparison against LAMMPS alone: bench/vs_peers.sh with PEERS=lammps (the system of
# bench/lammps_iso_compress.in, or of the file LAMMPS_INPUT names; granpack and LAMMPS run
# alternately, RUNS times each; every atom-steps/s and the median ratio granpack / LAMMPS).
# Usage: bench/vs_lammps.sh [GRANPACK_BINARY] [THREADS] [RUNS] [STEPS]
#   defaults: build/granpack, 1 thread, 3 runs, 20000 timed steps (40000 warm-up steps).
exec env PEERS=lammps bash "$(dirname "${BASH_SOURCE[0]}")/vs_peers.sh" "$@"
