#!/usr/bin/python3
"""A procedural HDR sky as a lat-long EXR for rendeq's environment light (docs/lights.md,
"Environment maps"): a zenith-to-horizon gradient, a darker ground and a sun disk with a soft
aureole. No downloaded assets. The map's orientation is rendeq's: the top row faces +Y, the image
centre -Z, u = 0.75 +X (row j, column i at theta = pi (j + 1/2) / H, phi = 2 pi ((i + 1/2) / W - 1/2)).

Usage: /usr/bin/python3 scripts/make_sky.py OUT.exr [--width 1024] [--height 512]
       [--sun-elevation 35] [--sun-azimuth 60] [--sun-radiance 3000] [--build build]
The sun's azimuth is measured from -Z towards +X (degrees); its angular radius is 1.5 degrees.
Written with rendeq's own EXR writer (the Python module of the build, docs/python.md).
"""
import argparse
import math
import os
import sys

import numpy as np


def sky(width, height, sun_elev_deg, sun_azim_deg, sun_radiance):
    theta = (np.arange(height) + 0.5) / height * math.pi           # from +Y
    phi = ((np.arange(width) + 0.5) / width - 0.5) * 2.0 * math.pi  # from -Z towards +X
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    d = np.stack([np.sin(th) * np.sin(ph), np.cos(th), -np.sin(th) * np.cos(ph)], axis=-1)
    up = d[..., 1]
    zenith, horizon, ground = np.array([0.25, 0.45, 1.0]), np.array([1.0, 1.0, 1.05]), np.array([0.18, 0.16, 0.14])
    t = np.clip(up, 0.0, 1.0)[..., None] ** 0.5
    img = np.where(up[..., None] >= 0.0, horizon * (1 - t) + zenith * t, ground * (1 - 0.5 * np.clip(-up, 0, 1))[..., None])
    e, a = math.radians(sun_elev_deg), math.radians(sun_azim_deg)
    s = np.array([math.cos(e) * math.sin(a), math.sin(e), -math.cos(e) * math.cos(a)])
    cos_g = np.clip(d @ s, -1.0, 1.0)
    gamma = np.arccos(cos_g)
    radius = math.radians(1.5)
    sun = (gamma <= radius).astype(np.float64)
    aureole = 2.0 * np.exp(-gamma / math.radians(6.0)) * (up >= 0)  # a glow around the sun
    img = img + aureole[..., None] * np.array([1.0, 0.9, 0.7]) + sun[..., None] * sun_radiance * np.array([1.0, 0.95, 0.85])
    return img.astype(np.float32)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out")
    p.add_argument("--width", type=int, default=1024)
    p.add_argument("--height", type=int, default=512)
    p.add_argument("--sun-elevation", type=float, default=35.0)
    p.add_argument("--sun-azimuth", type=float, default=60.0)
    p.add_argument("--sun-radiance", type=float, default=3000.0)
    p.add_argument("--build", default="build", help="the build directory whose python/ holds the rendeq module")
    a = p.parse_args()
    if a.width < 1 or a.height < 1:
        sys.exit("make_sky.py: width and height must be positive")
    sys.path.insert(0, os.path.join(a.build, "python"))
    import rendeq
    rendeq.write_exr(a.out, sky(a.width, a.height, a.sun_elevation, a.sun_azimuth, a.sun_radiance))
    print(f"make_sky.py: wrote {a.out} ({a.width}x{a.height})")


if __name__ == "__main__":
    main()
