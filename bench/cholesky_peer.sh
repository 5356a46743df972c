#!/bin/sh
# bench/cholesky_peer.sh — our supernodal Cholesky against CHOLMOD on the
# project's kind of matrices, in the same script on the same files.
#
#   bench/cholesky_peer.sh [MAX_N]        (default MAX_N = 1100000)
#
# Generates P1 Laplacians (+ mass) on jittered 2D triangle meshes and
# 3-unknowns-per-vertex membrane stiffness matrices on a jittered torus (closed
# 3D surface), vertices in random order, 50k–1M unknowns (bench/gen_matrices.c);
# writes them as Matrix Market files into $OUT (default build/cholesky-bench);
# builds bench_cholesky twice, with the bundled kernels (into $BUILD) and with
# make BLAS=openblas (into $BUILD-openblas), and runs both (AUTO ordering, 1
# thread) and the CHOLMOD peer (bench/cholesky_peer.c: supernodal, CHOLMOD's
# default ordering, OpenBLAS with 1 thread) on every file. Prints each run's JSON
# line and one ratio line per variant (ours / CHOLMOD; wall and process-CPU
# times, peak RSS). Heavy runs go under nice -n 10.
# Installs libsuitesparse-dev and libopenblas-dev with apt-get when missing.
set -e
cd "$(dirname "$0")/.."
MAX_N=${1:-1100000}
BUILD=${BUILD:-build}
OUT=${OUT:-$BUILD/cholesky-bench}
CC=${CC:-cc}

need=""
for p in libsuitesparse-dev libopenblas-dev; do
    dpkg -s "$p" >/dev/null 2>&1 || need="$need $p"
done
if [ -n "$need" ]; then
    SUDO=""
    [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get install -y -q $need >&2
fi

mkdir -p "$OUT"
$CC -O2 bench/gen_matrices.c -lm -o "$OUT/gen_matrices"
$CC -O2 bench/cholesky_peer.c -lcholmod -lm -o "$OUT/cholesky_peer"
BUILD_BLAS=${BUILD_BLAS:-$BUILD-openblas}
build_bench() { # build_bench DIR [BLAS=openblas]
    if ! make -s BUILD="$1" $2 "$1/bench_cholesky" >&2; then
        # another module may be half-written: link the benchmark against core + linalg only
        make -s BUILD="$1" $2 "$1/obj/core.o" "$1/obj/linalg.o" >&2
        if [ -n "$2" ]; then blas="-DINFL_USE_BLAS=1"; blaslib="-lopenblas -llapack"; else blas=""; blaslib=""; fi
        $CC -std=c11 -O2 -D_POSIX_C_SOURCE=200809L $blas -I. bench/bench_cholesky.c "$1/obj/core.o" "$1/obj/linalg.o" \
            -lm -lpthread $blaslib -o "$1/bench_cholesky"
    fi
}
# separate build directories: the Makefile does not rebuild objects when only BLAS changes
build_bench "$BUILD" ""
build_bench "$BUILD_BLAS" BLAS=openblas

# same BLAS settings for both sides (OPENBLAS_CORETYPE etc. are left as set)
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

field() { # field NAME JSON -> number
    printf '%s' "$2" | sed -n "s/.*\"$1\":\([-0-9.e+]*\).*/\1/p"
}
ratio() {
    awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.3f", a / b; else printf "null" }'
}
ratio_line() { # ratio_line NAME N VARIANT OURS PEER
    r=""
    for f in nnz_l flops analyze_cpu_s factor_s factor_cpu_s solve_s solve_cpu_s max_rss_mb rss_factor_mb; do
        r="$r,\"$f\":$(ratio "$(field $f "$4")" "$(field $f "$5")")"
    done
    echo "{\"bench\":\"cholesky\",\"case\":\"$1\",\"n\":$2,\"ratio_of\":\"inflatable-$3/cholmod\"$r}"
}

# kind, vertices per side, unknowns
for spec in p1:224 membrane:130 p1:448 membrane:258 p1:708 membrane:408 p1:1000 membrane:577; do
    kind=${spec%%:*}
    k=${spec#*:}
    if [ "$kind" = p1 ]; then n=$((k * k)); else n=$((3 * k * k)); fi
    [ "$n" -le "$MAX_N" ] || continue
    name="${kind}_${n}"
    file="$OUT/$name.mtx"
    [ -s "$file" ] || nice -n 10 "$OUT/gen_matrices" "$kind" "$k" 1 "$file"
    ours=$(nice -n 10 "$BUILD/bench_cholesky" "$file" --case "$name")
    echo "$ours"
    blas=$(nice -n 10 "$BUILD_BLAS/bench_cholesky" "$file" --case "$name")
    echo "$blas"
    peer=$(nice -n 10 "$OUT/cholesky_peer" "$file" --case "$name")
    echo "$peer"
    ratio_line "$name" "$n" bundled "$ours" "$peer"
    ratio_line "$name" "$n" openblas "$blas" "$peer"
done
