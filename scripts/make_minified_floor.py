#!/usr/bin/python3
"""Makes the mip-mapping study's scene (docs/textures.md, "Mip-mapping"): scenes/textures/fine-checker.png,
a 512x512 8-bit sRGB PNG of a checker of 2-texel squares (linear 0.1 and 0.7) whose brightness is
modulated by 32-texel tiles (0.5 - 1, a fixed hash), and scenes/minified-floor.json, a Lambertian floor
100 x 100 units textured by it (one repeat every 2 units: a texel is 4 mm) seen from 1 unit above it
towards the horizon, lit by a directional light: near the camera a pixel covers a few texels, at the
horizon thousands. No environment and one plane, so the path tracer and the local models see the same
direct light and differ only in how they filter the texture.

  scripts/make_minified_floor.py
"""
import json, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_textures import png, srgb_encode  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fine_checker(n=512, square=2, tile=32):
    out = bytearray()
    for y in range(n):
        for x in range(n):
            tx, ty = x // tile, y // tile
            # a fixed hash of the tile: brightness 0.5 - 1
            h = math.sin(12.9898 * tx + 78.233 * ty) * 43758.5453
            shade = 0.5 + 0.5 * (h - math.floor(h))
            lin = (0.7 if (x // square + y // square) % 2 == 0 else 0.1) * shade
            code = int(round(255 * srgb_encode(lin)))
            out += bytes((code, code, code))
    return out


def main():
    tex = os.path.join(ROOT, "scenes", "textures", "fine-checker.png")
    os.makedirs(os.path.dirname(tex), exist_ok=True)
    png(tex, 512, 512, fine_checker())
    scene = {
        "comment": "A strongly minified texture (made by scripts/make_minified_floor.py; docs/textures.md, \"Mip-mapping\").",
        "camera": {"position": [0, 1, 0], "look_at": [0, -1.5, -10], "fov": 50, "resolution": [320, 240]},
        "materials": {"floor": {"type": "lambert", "albedo": {"texture": "textures/fine-checker.png", "scale": [50, 50]}}},
        "shapes": [{"type": "quad", "material": "floor",
                    "vertices": [[-50, 0, 2], [50, 0, 2], [50, 0, -98], [-50, 0, -98]]}],
        "lights": [{"type": "directional", "direction": [0.3, -1, -0.4], "irradiance": 3}],
    }
    with open(os.path.join(ROOT, "scenes", "minified-floor.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
