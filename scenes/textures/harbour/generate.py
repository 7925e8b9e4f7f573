#!/usr/bin/env python3
"""Writes harbour.png and ripples.png, the environment and the bump map of
scenes/embm_water.toml.

harbour.png (256x256 RGB) is the environment scenes/embm_water.toml
reflects: what a water surface facing up sees, laid out by elevation (the
top row is high in the sky, the bottom rows the far shore at the horizon;
embm_water.tss's texture matrix maps the world-space reflection vector onto
it). A deep-blue-to-pale sky with drifting clouds (value noise), a sun with
a glow, and a harbour skyline along the bottom with lit windows, so every
ripple the bump map makes bends something with edges. Deterministic: no
random module, a fixed integer hash.

ripples.png (256x256 RGBA) is a tileable water surface as the bump stage
reads a PNG (X8L8V8U8-like): R = du and G = dv, the height field's slope
along u and v as two's-complement bytes (127 = +1), B = 255 (luminance),
A = 255. The height is a sum of sine waves with whole wave numbers, so the
texture wraps without a seam.
"""
import math
import struct
import zlib

SIZE = 256


def hash2(x, y, seed):
    h = (x * 374761393 + y * 668265263 + seed * 2246822519) & 0xFFFFFFFF
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFF) / 65535.0


def value_noise(x, y, seed):
    x0, y0 = math.floor(x), math.floor(y)
    fx, fy = x - x0, y - y0
    sx, sy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
    a, b = hash2(x0, y0, seed), hash2(x0 + 1, y0, seed)
    c, d = hash2(x0, y0 + 1, seed), hash2(x0 + 1, y0 + 1, seed)
    return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy


def clouds(u, v):
    total, amp, freq = 0.0, 0.5, 4.0
    for octave in range(5):
        total += amp * value_noise(u * freq * 1.6, v * freq, octave + 1)
        amp *= 0.5
        freq *= 2.0
    return max(0.0, min(1.0, (total - 0.48) * 3.0))


def building(i):
    """Height (as a share of the skyline band) and window seed of building i."""
    return 0.25 + 0.75 * hash2(i, 7, 99), i


def colour(x, y):
    u, v = (x + 0.5) / SIZE, (y + 0.5) / SIZE
    zen, hor = (22, 56, 140), (214, 200, 190)
    k = min(1.0, v / 0.8)
    c = [z + (h - z) * k for z, h in zip(zen, hor)]
    # Sun with a glow.
    d = math.hypot(u - 0.70, (v - 0.38) * 1.2)
    glow = max(0.0, 1.0 - d / 0.22) ** 2
    c = [ch + (255 - ch) * glow * 0.7 for ch in c]
    if d < 0.045:
        c = [255, 246, 214]
    # Clouds, thinner towards the horizon.
    w = clouds(u, v) * (1.0 - 0.6 * k)
    cloud = [236, 236, 244] if v < 0.5 else [240, 214, 200]
    c = [ch + (cl - ch) * w for ch, cl in zip(c, cloud)]
    # Skyline: the band v in 0.74..0.95, buildings 10 px wide.
    band_top, shore = 0.74, 0.95
    if v > band_top:
        i = x // 10
        height, seed = building(i)
        roof = shore - (shore - band_top) * height
        if v >= roof and v < shore:
            c = [38, 42, 62]
            wx, wy = x % 10, y % 6
            if 2 <= wx <= 7 and 1 <= wy <= 3 and hash2(x // 5, y // 6, seed) > 0.45:
                c = [255, 206, 96]
        elif v >= shore:
            # The far water: dark, with the lights' streaks.
            c = [20, 30, 52]
            if hash2(x // 3, y, 5) > 0.85:
                c = [150, 120, 70]
    return [max(0, min(255, int(round(ch)))) for ch in c]


WAVES = [
    # (cycles along u, cycles along v, amplitude, phase)
    (3, 1, 1.0, 0.0),
    (-2, 4, 0.7, 1.3),
    (5, -3, 0.45, 2.1),
    (1, 7, 0.3, 0.4),
    (9, 2, 0.2, 4.0),
    (-7, 8, 0.12, 5.5),
]


def slope(x, y):
    u, v = (x + 0.5) / SIZE, (y + 0.5) / SIZE
    du = dv = 0.0
    for a, b, amp, phase in WAVES:
        c = math.cos(2 * math.pi * (a * u + b * v) + phase) * amp
        du += c * a
        dv += c * b
    return du, dv


def png(path, rows, channels=3):
    def chunk(t, data):
        c = struct.pack(">I", len(data)) + t + data
        return c + struct.pack(">I", zlib.crc32(t + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2 if channels == 3 else 6, 0, 0, 0)
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    import os

    here = os.path.dirname(os.path.abspath(__file__))
    rows = [[ch for x in range(SIZE) for ch in colour(x, y)] for y in range(SIZE)]
    png(os.path.join(here, "..", "harbour.png"), rows)
    slopes = [[slope(x, y) for x in range(SIZE)] for y in range(SIZE)]
    peak = max(max(abs(du), abs(dv)) for row in slopes for du, dv in row)
    byte = lambda d: int(round(127 * d / peak)) & 0xFF
    rows = [[ch for du, dv in row for ch in (byte(du), byte(dv), 255, 255)] for row in slopes]
    png(os.path.join(here, "..", "ripples.png"), rows, channels=4)
