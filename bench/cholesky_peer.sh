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
# runs build/bench_cholesky (AUTO ordering, 1 thread, bundled kernels unless the
# library was built with BLAS=openblas) and the CHOLMOD peer (bench/cholesky_peer.c:
# supernodal, CHOLMOD's default ordering, OpenBLAS with 1 thread). Prints each
# side's JSON line and a ratio line (ours / CHOLMOD; wall and process-CPU times).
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
if ! make -s BUILD="$BUILD" "$BUILD/bench_cholesky" >&2; then
    # another module may be half-written: link the benchmark against core + linalg only
    make -s BUILD="$BUILD" "$BUILD/obj/core.o" "$BUILD/obj/linalg.o" >&2
    $CC -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -I. bench/bench_cholesky.c "$BUILD/obj/core.o" "$BUILD/obj/linalg.o" \
        -lm -lpthread $( [ "$BLAS" = openblas ] && echo -lopenblas -llapack ) -o "$BUILD/bench_cholesky"
fi

# same BLAS settings for both sides (OPENBLAS_CORETYPE etc. are left as set)
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

field() { # field NAME JSON -> number
    printf '%s' "$2" | sed -n "s/.*\"$1\":\([-0-9.e+]*\).*/\1/p"
}
ratio() {
    awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.3f", a / b; else printf "null" }'
}

# kind, vertices per side, unknowns
for spec in p1:224 membrane:130 p1:448 membrane:258 p1:708 membrane:408 p1:1000 membrane:577; do
    kind=${spec%%:*}
    k=${spec#*:}
    if [ "$kind" = p1 ]; then n=$((k * k)); else n=$((3 * k * k)); fi
    [ "$n" -le "$MAX_N" ] || continue
    name="${kind}_${n}"
    file="$OUT/$name.mtx"
    [ -s "$file" ] || nice "$OUT/gen_matrices" "$kind" "$k" 1 "$file"
    ours=$(nice "$BUILD/bench_cholesky" "$file" --case "$name")
    peer=$(nice "$OUT/cholesky_peer" "$file" --case "$name")
    echo "$ours"
    echo "$peer"
    echo "{\"bench\":\"cholesky\",\"case\":\"$name\",\"n\":$n,\"ratio_of\":\"inflatable/cholmod\"," \
         "\"nnz_l\":$(ratio "$(field nnz_l "$ours")" "$(field nnz_l "$peer")")," \
         "\"flops\":$(ratio "$(field flops "$ours")" "$(field flops "$peer")")," \
         "\"factor_s\":$(ratio "$(field factor_s "$ours")" "$(field factor_s "$peer")")," \
         "\"factor_cpu_s\":$(ratio "$(field factor_cpu_s "$ours")" "$(field factor_cpu_s "$peer")")," \
         "\"solve_s\":$(ratio "$(field solve_s "$ours")" "$(field solve_s "$peer")")," \
         "\"solve_cpu_s\":$(ratio "$(field solve_cpu_s "$ours")" "$(field solve_cpu_s "$peer")")," \
         "\"max_rss_mb\":$(ratio "$(field max_rss_mb "$ours")" "$(field max_rss_mb "$peer")")}" | tr -d '\n' | sed 's/, /,/g'
    echo
done
