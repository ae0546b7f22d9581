#!/bin/sh
# Seeds corpus/read_mesh/ with the mesh fixtures, each prefixed by the byte that picks its reader,
# and corpus/read_image/ with small PNGs.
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

# corpus/read_image/: small grayscale PNGs (8-bit, 16-bit, gray + alpha), written by Python.
mkdir -p corpus/read_image
python3 - <<'PY'
import struct, zlib
def png(path, width, height, colour, depth, rows):
    chunk = lambda kind, data: struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    raw = b"".join(b"\0" + row for row in rows)
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, 0)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
png("corpus/read_image/gray8.png", 8, 6, 0, 8, [bytes((x * 30 + y * 7) % 256 for x in range(8)) for y in range(6)])
png("corpus/read_image/gray16.png", 12, 9, 0, 16, [b"".join(struct.pack(">H", 20000 + (x > 5) * 9000 + y * 50) for x in range(12)) for y in range(9)])
png("corpus/read_image/gray_alpha8.png", 5, 5, 4, 8, [bytes(v for x in range(5) for v in (100 + x, 255 * (x != 2))) for y in range(5)])
PY
