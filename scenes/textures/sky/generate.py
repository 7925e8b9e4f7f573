#!/usr/bin/env python3
"""Writes the six 32x32 faces of the sky cube used by scenes/cube_reflect.toml.

World z is up (the scenes' quad lies in z = 0). Each texel's colour is a
function of the direction through its centre (face table of the Vulkan
specification, "Cube Map Face Selection"; the same as
texstage_model::cube::face_direction), so the faces meet without seams:
a blue sky above the horizon with 12 azimuth stripes near it, a brown
checkered ground below. Faces in D3DCUBEMAP_FACES order: px nx py ny pz nz.
"""
import math
import struct
import zlib

SIZE = 32
NAMES = ["px", "nx", "py", "ny", "pz", "nz"]


def face_direction(face, sc, tc):
    return [
        (1.0, -tc, -sc),
        (-1.0, -tc, sc),
        (sc, 1.0, tc),
        (sc, -1.0, -tc),
        (sc, -tc, 1.0),
        (-sc, -tc, -1.0),
    ][face]


def colour(d):
    x, y, z = d
    if z >= 0.0:
        zen, hor = (40, 90, 200), (200, 225, 255)
        k = min(1.0, z * 1.6)
        c = [h + (w - h) * k for h, w in zip(hor, zen)]
        if z < 0.25 and int((math.atan2(y, x) + math.pi) / (2 * math.pi) * 12) % 2 == 0:
            c = [v * 0.8 for v in c]
        return c
    u, v = x / -z, y / -z
    checker = (math.floor(u * 2) + math.floor(v * 2)) % 2
    return [110, 85, 60] if checker else [70, 55, 40]


def png(path, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    def chunk(t, data):
        c = struct.pack(">I", len(data)) + t + data
        return c + struct.pack(">I", zlib.crc32(t + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 6, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


for face, name in enumerate(NAMES):
    rows = []
    for j in range(SIZE):
        row = []
        for i in range(SIZE):
            sc = 2.0 * (i + 0.5) / SIZE - 1.0
            tc = 2.0 * (j + 0.5) / SIZE - 1.0
            d = face_direction(face, sc, tc)
            l = math.sqrt(sum(c * c for c in d))
            r, g, b = colour([c / l for c in d])
            row += [round(r), round(g), round(b), 255]
        rows.append(row)
    png(f"{name}.png", rows)
