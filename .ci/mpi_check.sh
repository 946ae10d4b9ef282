#!/usr/bin/env bash
# The MPI checks of .ci/run (feature `mpi`; needs Open MPI and libclang, which .ci/run
# installs): runs split over 2 and 3 ranks on loopback (oversubscribed on 2 cores) must give,
# bit for bit, what one process gives.
#  1. examples/mpi_split: the library's split run against one process (2D dam break, the
#     default tank with mDBC and the paddle, a 3D dam break), compared in the example.
#  2. `mpirun -np N sphwave run`: gauges.csv, analysis.csv and the VTK snapshots of the
#     default case, the dam-break case and the 3D flume case, compared with `cmp` against a
#     run without mpirun, and the summary's steps, particles and pair interactions (summed
#     over the ranks).
set -euo pipefail
cd "$(dirname "$0")/.."
# One thread per rank: the ranks already oversubscribe the cores.
export RAYON_NUM_THREADS=1
mpirun=(mpirun --allow-run-as-root --oversubscribe)
cargo clippy --release --features mpi --lib --bin sphwave --example mpi_split -- -D warnings
cargo build --release --features mpi --example mpi_split --bin sphwave
for np in 2 3; do
    for case in dambreak2d tank2d dambreak3d; do
        "${mpirun[@]}" -np "$np" target/release/examples/mpi_split --case "$case"
    done
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sphwave=target/release/sphwave
for spec in "default::1.0" "dam_break:cases/dam_break.toml:0.3" "flume_3d:cases/flume_3d.toml:0.1"; do
    IFS=: read -r name case end <<<"$spec"
    args=(--quiet --end-time "$end" run)
    [ -n "$case" ] && args+=("$case")
    "$sphwave" --out "$tmp/$name-1" "${args[@]}"
    for np in 2 3; do
        "${mpirun[@]}" -np "$np" "$sphwave" --out "$tmp/$name-$np" "${args[@]}"
        files=$(cd "$tmp/$name-1" && ls gauges.csv analysis.csv vtk/*.vtk 2>/dev/null || true)
        for f in $files; do
            cmp "$tmp/$name-1/$f" "$tmp/$name-$np/$f"
        done
        # The run statistics summed over the ranks: the single process's counts.
        for key in steps particles pair_interactions; do
            a=$(grep -m1 "^  \"$key\":" "$tmp/$name-1/summary.json")
            b=$(grep -m1 "^  \"$key\":" "$tmp/$name-$np/summary.json")
            [ "$a" = "$b" ] || { echo "summary $key: $a (1 process) vs $b ($np ranks)"; exit 1; }
        done
        echo "sphwave run $name to $end s on $np ranks: $(echo $files | wc -w) files identical to one process, steps, particles and pair interactions too"
    done
done
