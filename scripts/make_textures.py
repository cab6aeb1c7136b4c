#!/usr/bin/python3
"""Makes the textured Cornell box (docs/textures.md, "Speed"): scenes/textures/tiles.png, a 512x512
8-bit sRGB PNG of grey tiles (linear 0.7 - 1) with grout (no downloaded assets), and
scenes/cornell-box-textured.json, scenes/cornell-box.json with its white material's albedo textured
by it ({"texture": ..., "scale": [2, 2], "factor": the white albedo / the texture's mean}).

  scripts/make_textures.py      (re-run after changing scenes/cornell-box.json)
"""
import json, math, os, struct, zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def png(path, w, h, rgb):
    """An 8-bit RGB PNG [PNG specification, 2nd ed., sec. 11.2.2 IHDR, 11.2.4 IDAT, filter type 0]."""
    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xffffffff)
    raw = b"".join(b"\0" + bytes(rgb[y * w * 3:(y + 1) * w * 3]) for y in range(h))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def srgb_encode(c):
    """Linear to sRGB, the inverse of IEC 61966-2-1:1999, sec. 5.2 (rendeq decodes with the same curve)."""
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


def srgb_decode(v):
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


def tiles(n=512, count=8):
    """Tiles of linear brightness 0.7 - 1 with grout of 0.7, as 8-bit sRGB codes, and their mean linear value."""
    out, total = bytearray(), 0.0
    for y in range(n):
        for x in range(n):
            u, v = x / n * count, y / n * count
            fu, fv = u - math.floor(u), v - math.floor(v)
            grout = min(fu, 1 - fu, fv, 1 - fv) < 0.04
            shade = 0.85 + 0.15 * math.sin(2 * math.pi * (math.floor(u) * 0.37 + math.floor(v) * 0.61))
            code = int(round(255 * srgb_encode(0.7 if grout else shade)))
            out += bytes((code, code, code))
            total += srgb_decode(code / 255)
    return out, total / (n * n)


def main():
    tex = os.path.join(ROOT, "scenes", "textures", "tiles.png")
    os.makedirs(os.path.dirname(tex), exist_ok=True)
    rgb, mean = tiles()
    png(tex, 512, 512, rgb)
    with open(os.path.join(ROOT, "scenes", "cornell-box.json")) as f:
        scene = json.load(f)
    white = scene["materials"]["white"]
    # factor = white / the texture's mean: the same mean albedo as the plain box, so that paths have
    # the same length on average and the per-path costs compare the texture lookups.
    white["albedo"] = {"texture": "textures/tiles.png", "scale": [2, 2],
                       "factor": [round(c / mean, 6) for c in white["albedo"]]}
    scene["comment"] = ("The Cornell box with its white surfaces textured by textures/tiles.png (made by "
                        "scripts/make_textures.py; docs/textures.md, \"Speed\").")
    with open(os.path.join(ROOT, "scenes", "cornell-box-textured.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
