"""Renders a rendeq JSON scene of Lambert quads and quad area lights (scenes/cornell-box.json) with
Blender's Cycles, for `scripts/bench.py cycles` (docs/speed.md, "Against Cycles"). Optional: needs
Blender (Debian 12: `apt-get install blender`, 3.4), not installed by scripts/install-deps.sh.

  blender -b --factory-startup --python scripts/cycles_cornell.py -- --scene scenes/cornell-box.json \
      --spp 64 --out X.exr --threads 2 [--seed 1] [--resolution WxH]

The same scene, the same estimand:
  - geometry: each quad as rendeq splits it, triangles (v0,v1,v2) and (v0,v2,v3) (the Cornell walls are
    not quite planar), front face counter-clockwise in both; millimetres scaled to metres (radiance does
    not depend on scale; Cycles' ray offsets and clipping do), camera clip_end 1 km;
  - materials: a Lambert albedo as a Diffuse BSDF of roughness 0 (Cycles' Oren-Nayar at roughness 0 is
    Lambert);
  - emission: an Emission shader of colour = the JSON radiance and strength 1 (Cycles' Emission closure
    is radiance: a surface of colour C and strength S renders as C*S seen directly; no factor pi for
    mesh emitters, unlike its lamp objects, whose strength is in watts); one-sided like rendeq's
    (emission: two_sided false) through the Backfacing output, two-sided when the JSON says so;
  - camera: pinhole at position, looking at look_at with up, rendeq's fov is the vertical one
    (docs/scene-format.md), so sensor_fit VERTICAL and angle_y = fov;
  - film: box pixel filter of width 1 pixel (rendeq's uniform position inside the pixel), no adaptive
    sampling, no denoising, no clamping, no light-path filters (caustics on, filter glossy 0), 1024
    bounces of every kind (rendeq's depth is unlimited; Russian roulette ends paths in both), world
    black with strength 0, film not transparent, view transform Standard, look None, exposure 0,
    written as a linear float (32-bit) ZIP OpenEXR (the view transform is not applied to EXR files);
  - Cycles' own defaults otherwise (its MIS between light and BSDF sampling, its light threshold, its
    Russian roulette).
Prints one line `CYCLES_JSON {...}`: render_seconds is bpy.ops.render.render() alone, which includes
Cycles' scene sync and BVH build but not Blender's start-up, the scene's construction or the EXR write.
"""
import argparse, json, math, os, sys, time

import bpy
from mathutils import Matrix, Vector

MM = 0.001  # scene millimetres to Blender metres


def args_after_dashes():
    ap = argparse.ArgumentParser(prog="cycles_cornell.py")
    ap.add_argument("--scene", required=True)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--out", required=True)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--resolution", default="", help="WxH, overrides the camera's")
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return ap.parse_args(argv)


def rgb(v):
    return [float(v)] * 3 if isinstance(v, (int, float)) else [float(x) for x in v]


def make_material(name, albedo, emission, two_sided):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    diff = nt.nodes.new("ShaderNodeBsdfDiffuse")
    diff.inputs["Color"].default_value = (*albedo, 1.0)
    diff.inputs["Roughness"].default_value = 0.0
    surf = diff.outputs["BSDF"]
    if emission is not None and max(emission) > 0:
        em = nt.nodes.new("ShaderNodeEmission")
        em.inputs["Color"].default_value = (*emission, 1.0)
        em.inputs["Strength"].default_value = 1.0
        em_out = em.outputs["Emission"]
        if not two_sided:  # front face only: mix to a black emission on the back
            geo = nt.nodes.new("ShaderNodeNewGeometry")
            off = nt.nodes.new("ShaderNodeEmission")
            off.inputs["Strength"].default_value = 0.0
            mix = nt.nodes.new("ShaderNodeMixShader")
            nt.links.new(geo.outputs["Backfacing"], mix.inputs["Fac"])
            nt.links.new(em_out, mix.inputs[1])
            nt.links.new(off.outputs["Emission"], mix.inputs[2])
            em_out = mix.outputs["Shader"]
        add = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(surf, add.inputs[0])
        nt.links.new(em_out, add.inputs[1])
        surf = add.outputs["Shader"]
    nt.links.new(surf, out.inputs["Surface"])
    return m


def build(js, res):
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob, do_unlink=True)
    sc = bpy.context.scene
    mats = {}
    for i, shp in enumerate(js["shapes"]):
        if shp.get("type") != "quad":
            sys.exit(f"cycles_cornell.py: shape {i} is a {shp.get('type')!r}; only quads are supported")
        md = js["materials"][shp["material"]]
        if md.get("type", "lambert") != "lambert":
            sys.exit(f"cycles_cornell.py: material {shp['material']!r} is not lambert")
        em = shp.get("emission")
        key = (shp["material"], json.dumps(em, sort_keys=True))
        if key not in mats:
            mats[key] = make_material(f"m{len(mats)}", rgb(md.get("albedo", 0.5)),
                                      rgb(em["radiance"]) if em else None, bool(em and em.get("two_sided")))
        v = [Vector(p) * MM for p in shp["vertices"]]
        me = bpy.data.meshes.new(shp.get("name", f"quad{i}"))
        me.from_pydata(v, [], [(0, 1, 2), (0, 2, 3)])
        me.materials.append(mats[key])
        me.update()
        ob = bpy.data.objects.new(me.name, me)
        sc.collection.objects.link(ob)
    c = js["camera"]
    if c.get("type", "pinhole") != "pinhole":
        sys.exit("cycles_cornell.py: only pinhole cameras")
    pos, at, up = Vector(c["position"]) * MM, Vector(c["look_at"]) * MM, Vector(c.get("up", [0, 1, 0]))
    fwd = (at - pos).normalized()
    right = fwd.cross(up).normalized()  # rendeq: image right = forward x up
    upv = right.cross(fwd)
    cd = bpy.data.cameras.new("cam")
    cd.lens_unit = "FOV"
    cd.sensor_fit = "VERTICAL"
    cd.angle_y = math.radians(float(c.get("fov", 45)))
    cd.clip_start, cd.clip_end = 1e-4, 1000.0
    cam = bpy.data.objects.new("cam", cd)
    m = Matrix.Identity(4)
    for r in range(3):  # Blender's camera looks down its local -Z with +Y up and +X right
        m[r][0], m[r][1], m[r][2], m[r][3] = right[r], upv[r], -fwd[r], pos[r]
    cam.matrix_world = m
    sc.collection.objects.link(cam)
    sc.camera = cam
    w, h = res
    sc.render.resolution_x, sc.render.resolution_y = w, h
    sc.render.resolution_percentage = 100
    sc.render.pixel_aspect_x = sc.render.pixel_aspect_y = 1.0
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (0, 0, 0, 1)
    bg.inputs["Strength"].default_value = 0.0
    sc.world = world


def settings(a):
    sc = bpy.context.scene
    r, cy = sc.render, sc.cycles
    r.engine = "CYCLES"
    cy.device = "CPU"
    cy.samples = a.spp
    cy.use_adaptive_sampling = False
    cy.use_denoising = False
    cy.seed = a.seed
    cy.use_animated_seed = False
    cy.pixel_filter_type = "BOX"
    cy.filter_width = 1.0
    for k in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces", "volume_bounces",
              "transparent_max_bounces"):
        setattr(cy, k, 1024)
    cy.sample_clamp_direct = cy.sample_clamp_indirect = 0.0
    cy.caustics_reflective = cy.caustics_refractive = True
    cy.blur_glossy = 0.0
    r.film_transparent = False
    r.threads_mode = "FIXED"
    r.threads = a.threads
    vs = sc.view_settings
    vs.view_transform, vs.look, vs.exposure, vs.gamma = "Standard", "None", 0.0, 1.0
    im = r.image_settings
    im.file_format, im.color_mode, im.color_depth, im.exr_codec = "OPEN_EXR", "RGB", "32", "ZIP"


def main():
    a = args_after_dashes()
    with open(a.scene) as f:
        js = json.load(f)
    res = tuple(int(x) for x in a.resolution.split("x")) if a.resolution else tuple(js["camera"]["resolution"])
    build(js, res)
    settings(a)
    t0 = time.perf_counter()
    bpy.ops.render.render()
    secs = time.perf_counter() - t0
    out = os.path.abspath(a.out)
    bpy.data.images["Render Result"].save_render(out)
    print("CYCLES_JSON " + json.dumps({"render_seconds": secs, "spp": a.spp, "seed": a.seed, "threads": a.threads,
                                       "resolution": list(res), "out": out, "blender": bpy.app.version_string}),
          flush=True)


main()
