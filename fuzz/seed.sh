#!/bin/sh
# Seeds corpus/read_mesh/ with the mesh fixtures, each prefixed by the byte that picks its reader.
set -e
cd "$(dirname "$0")"
mkdir -p corpus/read_mesh
fixtures=../tests/fixtures/meshes
for entry in cube.obj:0 strip_seam.obj:0 cube_ascii.ply:1 cube_le.ply:1 cube_be.ply:1 \
    cube.off:2 cube_ascii.stl:3 cube_binary.stl:3; do
    name=${entry%%:*}
    selector=${entry##*:}
    { printf "\\00$selector"; cat "$fixtures/$name"; } > "corpus/read_mesh/$name"
    { printf '\004'; cat "$fixtures/$name"; } > "corpus/read_mesh/any_$name"
done
