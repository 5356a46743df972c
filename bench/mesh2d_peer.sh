#!/bin/bash
# Peer benchmark for bench_mesh2d: Gmsh (Debian package; 4.8 on bookworm) on the same
# geometry (unit square, circular hole r = 0.25 in 400 segments) with the same size
# field (uniform h), against our mesher at the same h (max edge h, min angle 28: more
# triangles) and at the h that gives about Gmsh's triangle count with min angle 33 (better
# than Gmsh's minimum). Gmsh algorithm 5 (Delaunay) at both sizes, 6 (Frontal-Delaunay) at
# the coarse one. Prints JSON lines with both figures and
# the ratio of triangles per CPU second. Usage: bench/mesh2d_peer.sh [BUILD_DIR]
set -e
BUILD=${1:-${BUILD:-build}}
if ! command -v gmsh >/dev/null 2>&1; then
    apt-get update -qq >/dev/null && apt-get install -y -qq gmsh >/dev/null
fi
[ -x "$BUILD/bench_mesh2d" ] || { echo "build $BUILD/bench_mesh2d first (make BUILD=$BUILD)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ver=$(gmsh --version 2>&1 | head -n 1)
for h in 0.003 0.0014; do
    "$BUILD/bench_mesh2d" --geo "$tmp/sq.geo" "$h"
    algs="5 6"
    [ "$h" = 0.0014 ] && algs="5"
    for alg in $algs; do
        TIMEFORMAT='%R %U %S'
        { time gmsh "$tmp/sq.geo" -2 -nt 1 -string "Mesh.Algorithm=$alg;" -format msh2 -o "$tmp/out.msh" >"$tmp/gmsh.log" 2>&1 ; } 2>"$tmp/time"
        read -r wall user sys <"$tmp/time"
        q=$("$BUILD/bench_mesh2d" --quality "$tmp/out.msh")
        gtri=$(echo "$q" | sed -E 's/.*"triangles":([0-9]+).*/\1/')
        gmin=$(echo "$q" | sed -E 's/.*"min_angle":([0-9.]+).*/\1/')
        gmean=$(echo "$q" | sed -E 's/.*"mean_min_angle":([0-9.]+).*/\1/')
        # ours: same h (max edge h), and h scaled to about Gmsh's triangle count
        same=$("$BUILD/bench_mesh2d" --square-hole 28 0 "$h" "square_hole_h$h")
        ntri=$(echo "$same" | sed -E 's/.*"triangles":([0-9]+).*/\1/')
        scale=$(awk -v a="$ntri" -v b="$gtri" 'BEGIN { printf "%.6g", 0.96 * sqrt(a / b) }')
        heq=$(awk -v h="$h" -v s="$scale" 'BEGIN { printf "%.6g", h * s }')
        eq=$("$BUILD/bench_mesh2d" --square-hole 33 0 "$heq" "square_hole_q33_heq$heq")
        for ours in "$same" "$eq"; do
            otri=$(echo "$ours" | sed -E 's/.*"triangles":([0-9]+).*/\1/')
            ocpu=$(echo "$ours" | sed -E 's/.*"cpu_seconds":([0-9.]+).*/\1/')
            omin=$(echo "$ours" | sed -E 's/.*"min_angle":([0-9.]+).*/\1/')
            omean=$(echo "$ours" | sed -E 's/.*"mean_min_angle":([0-9.]+).*/\1/')
            oname=$(echo "$ours" | sed -E 's/.*"case":"([^"]+)".*/\1/')
            awk -v h="$h" -v alg="$alg" -v ver="$ver" -v gt="$gtri" -v gw="$wall" -v gu="$user" -v gs="$sys" \
                -v gmin="$gmin" -v gmean="$gmean" -v on="$oname" -v ot="$otri" -v oc="$ocpu" -v omin="$omin" -v omean="$omean" \
                'BEGIN { gc = gu + gs; grate = gt / gc; orate = ot / oc;
                  printf "{\"bench\":\"mesh2d_peer\",\"case\":\"square_hole_h%s_gmsh_alg%s\",\"n\":%d,\"peer\":\"gmsh %s\",\"peer_triangles\":%d,\"peer_seconds\":%s,\"peer_cpu_seconds\":%.3f,\"peer_tri_per_cpu_s\":%.0f,\"peer_min_angle\":%s,\"peer_mean_min_angle\":%s,\"ours\":\"%s\",\"triangles\":%d,\"cpu_seconds\":%s,\"tri_per_cpu_s\":%.0f,\"min_angle\":%s,\"mean_min_angle\":%s,\"ratio_tri_per_s\":%.1f}\n",
                  h, alg, ot, ver, gt, gw, gc, grate, gmin, gmean, on, ot, oc, orate, omin, omean, orate / grate }'
        done
    done
done
