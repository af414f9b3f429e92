#!/usr/bin/env bash
# Seed corpora for the fuzz targets, made from data/reference (shipped) with the interlock binary
# (argument 1, default ../target/release/interlock). Writes fuzz/corpus/<target>/ (not committed).
set -euo pipefail
cd "$(dirname "$0")"
bin=${1:-../target/release/interlock}
ref=../data/reference
mkdir -p corpus/{puz,xmpuzzle,obj,stl,ply,threemf,viewer_api}
n=0
for f in $(find "$ref/puzzles" -name '*.puz' | sort) $(find "$ref/volumes" -name '*.vol' | sort); do
  n=$((n + 1))
  cp "$f" "corpus/puz/ref_$n"
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
i=0
for f in $(find "$ref/puzzles" -name '*.puz' | sort | awk 'NR % 6 == 1'); do
  i=$((i + 1))
  "$bin" convert "$f" "corpus/xmpuzzle/ref_$i.xmpuzzle" >/dev/null
  gunzip -c "corpus/xmpuzzle/ref_$i.xmpuzzle" > "corpus/xmpuzzle/plain_$i" || true
  if [ "$i" -le 3 ]; then
    for fmt in obj stl 3mf; do
      "$bin" export "$f" --format "$fmt" --out "$tmp/$i-$fmt" >/dev/null
    done
  fi
done
cp "$tmp"/1-obj/piece1.obj "$tmp"/2-obj/piece2.obj corpus/obj/ 2>/dev/null || true
j=0
for f in "$tmp"/*-stl/piece1.stl; do j=$((j + 1)); cp "$f" "corpus/stl/piece_$j.stl"; done
j=0
for f in "$tmp"/*-3mf/*.3mf; do j=$((j + 1)); cp "$f" "corpus/threemf/pieces_$j.3mf"; done
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' > corpus/obj/tetra.obj
printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > corpus/ply/tetra_ascii.ply
{ printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n';
  printf '\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00';
  printf '\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00'; } > corpus/ply/tri_binary.ply
printf '{"offsets":[[0,0,0],[0,0,0],[0,0,0]],"pieces":[0],"direction":"+x","distance":1}' > corpus/viewer_api/move
printf '{"offsets":[[0,0,0],[0,0,0],[0,0,0]],"pieces":[0,1],"direction":"-y","distance":3}' > corpus/viewer_api/group
printf '{"offsets":[[1,0,0],[0,0,0],[0,0,0]],"pieces":[2],"direction":"+z","distance":1}' > corpus/viewer_api/last
echo "seeded: $(for d in corpus/*; do printf '%s=%s ' "$(basename "$d")" "$(ls "$d" | wc -l)"; done)"
