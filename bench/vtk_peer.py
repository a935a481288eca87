#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The polygonal peer of isoplane: VTK's vtkFlyingEdges3D plus an OpenGL render of the mesh, on
exactly isorender's pixel grid, camera and lighting (docs/results/2026-12-12-speed-vs-error.md, docs/results/2026-12-24-turntable-race.md).

Run it under Xvfb (Debian's VTK 9.1 has only the X11 window; shared/notes/vtk-peer.md):
    xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/python3 bench/vtk_peer.py \
        builtin:sphere:256 --iso 127.5 --view 30,20 --threads 2 -o peer.png --raw-out peer.rgba
or with --jobs FILE (a JSON list of objects with the same keys as the options: input, iso, view or
view_dir, scale, threads, png, raw) to measure many scenes in one process, one window and one X
connection (opening a connection per window fails intermittently under Xvfb). One JSON line per
scene on standard output: extract_s (Flying Edges' Update, the SMP threads given), first_render_s
(the first Render of the new mesh: upload plus draw), steady_render_s (median of --runs further
Renders), triangles, width, height, vtk_version, smp_backend, threads, multisamples; and the three
phases' process CPU time, every thread's (extract_cpu_s, first_render_cpu_s, steady_render_cpu_s).

The scene options of isorender (render/scene_options.h) have VTK's counterparts: --surface
ISO[,OPACITY[,R,G,B]] (repeatable; job key surfaces) extracts one Flying Edges mesh per layer
(extract_s is their sum) and, when a layer is translucent, renders with depth peeling as ParaView
does (--max-peels, occlusion ratio 0); --clip NX,NY,NZ,D and --crop X0:X1,Y0:Y1,Z0:Z1 (clip, crop)
become the mapper's clipping planes (at most 6 in all; VTK draws no caps); --eye, --look-at, --fov,
--near, --size (eye, look_at, fov, near, size) a perspective vtkCamera on the same pixel grid.

Camera (render/camera/camera.h, makeCamera): d = view direction, u = normalize(d x up), v = d x u (down the
screen); pixel (i, j) covers image-plane [i, i+1) x [j, j+1) from (origin_u, origin_v) in steps of
pixel_size. VTK: parallel projection, direction of projection d, view up -v, parallel scale
height * pixel_size / 2 (half the viewport's height), window width x height, focal point at the
world position of the image centre. The clipping range spans the volume's box along d.

Lighting (render/shading.h defaults): one white headlight; ambient 0.12 and diffuse 0.78 of the
surface colour (0.90, 0.86, 0.78), specular 0.25 white with power 24. VTK's single-headlight shader
computes Blinn-Phong with the half vector along the view, which equals isoplane's for a headlight.
No anti-aliasing unless --multisamples (a new vtkRenderWindow would ask for 8); the framebuffer is read as RGBA over a black, transparent
background, so its colour is premultiplied, as in the raw format formats/image/SPEC.md describes.
"""

import argparse
import json
import math
import os
import statistics
import struct
import sys
import time

import numpy as np
import vtk
from vtk.util import numpy_support

SURFACE = (0.90, 0.86, 0.78)
AMBIENT, DIFFUSE, SPECULAR, SHININESS = 0.12, 0.78, 0.25, 24.0


# ---- volumes ---------------------------------------------------------------------------------
def sphere_volume(n):
    """formats/volume/builtin.h makeSphereVolume: clamp(round(127.5 - (|p-c| - 0.47n) 255/8))."""
    c = (n - 1) / 2.0
    ax = (np.arange(n, dtype=np.float64) - c) ** 2
    out = np.empty((n, n, n), dtype=np.uint8)  # [z][y][x]
    radius = 0.47 * n
    for z in range(n):
        dist = np.sqrt(ax[None, :] + ax[:, None] + ax[z])
        f = 127.5 - (dist - radius) * 255.0 / 8.0
        # std::round rounds halves away from zero; values are clamped to >= 0 first.
        out[z] = np.floor(np.clip(f, 0, 255) + 0.5).astype(np.uint8)
    return out, (1.0, 1.0, 1.0)


def marschner_lobb_volume(n):
    """makeMarschnerLobbVolume: float32 samples of the function at -1 + 2i/(n-1)."""
    alpha, fm = 0.25, 6.0
    t = -1.0 + 2.0 * np.arange(n, dtype=np.float64) / (n - 1)
    out = np.empty((n, n, n), dtype=np.float32)
    r = np.sqrt(t[None, :] ** 2 + t[:, None] ** 2)  # [y][x]
    rho = np.cos(2 * math.pi * fm * np.cos(math.pi * r / 2))
    for z in range(n):
        out[z] = ((1 - math.sin(math.pi * t[z] / 2) + alpha * (1 + rho)) / (2 * (1 + alpha))).astype(np.float32)
    return out, (1.0, 1.0, 1.0)


NRRD_TYPES = {"uchar": np.uint8, "unsigned char": np.uint8, "uint8": np.uint8, "char": np.int8, "int8": np.int8,
              "short": np.int16, "int16": np.int16, "ushort": np.uint16, "unsigned short": np.uint16,
              "uint16": np.uint16, "int": np.int32, "int32": np.int32, "uint": np.uint32,
              "uint32": np.uint32, "float": np.float32, "double": np.float64}


def nrrd_volume(path):
    """A detached-header raw NRRD (the shared datasets); other encodings are not needed here."""
    fields = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if ":" in line and not line.startswith("#"):
                k, v = line.split(":", 1)
                fields[k.strip()] = v.strip()
    if fields.get("encoding", "raw") != "raw" or "data file" not in fields:
        raise SystemExit(f"vtk_peer.py: {path}: only detached raw NRRD headers are supported.")
    dims = [int(s) for s in fields["sizes"].split()]
    spacing = tuple(float(s) for s in fields.get("spacings", "1 1 1").split())
    dtype = np.dtype(NRRD_TYPES[fields["type"]])
    dtype = dtype.newbyteorder(">" if fields.get("endian", "little") == "big" else "<")
    raw = os.path.join(os.path.dirname(path), fields["data file"])
    data = np.fromfile(raw, dtype=dtype, count=dims[0] * dims[1] * dims[2])
    return data.reshape(dims[2], dims[1], dims[0]), spacing


def load_volume(spec):
    if spec.startswith("builtin:"):
        parts = spec.split(":")
        if parts[1] == "sphere":
            return sphere_volume(int(parts[2]) if len(parts) > 2 else 256)
        if parts[1] == "marschner-lobb":
            return marschner_lobb_volume(int(parts[2]) if len(parts) > 2 else 64)
        raise SystemExit(f"vtk_peer.py: unknown built-in volume {spec}.")
    return nrrd_volume(spec)


def to_image_data(arr, spacing):
    img = vtk.vtkImageData()
    img.SetDimensions(arr.shape[2], arr.shape[1], arr.shape[0])
    img.SetSpacing(*spacing)
    img.SetOrigin(0, 0, 0)
    flat = np.ascontiguousarray(arr).reshape(-1)
    if flat.dtype.byteorder == ">":
        flat = flat.astype(flat.dtype.newbyteorder("="))
    scalars = numpy_support.numpy_to_vtk(flat, deep=1)
    img.GetPointData().SetScalars(scalars)
    return img


# ---- camera (render/view.cpp) ------------------------------------------------------------------
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def make_camera(dims, spacing, view=None, view_dir=None, scale=1.0):
    if view_dir is not None:
        n = math.sqrt(dot(view_dir, view_dir))
        d = tuple(c / n for c in view_dir)
    else:
        az, el = (math.radians(x) for x in (view or (30.0, 20.0)))
        d = (-math.cos(el) * math.cos(az), -math.cos(el) * math.sin(az), -math.sin(el))
    up = (0.0, 0.0, 1.0)
    if math.sqrt(dot(cross(d, up), cross(d, up))) < 1e-6:
        up = (0.0, 1.0, 0.0)
    u = cross(d, up)
    ul = math.sqrt(dot(u, u))
    u = tuple(c / ul for c in u)
    v = cross(d, u)
    corners = [(((i >> 2) & 1) * (dims[0] - 1) * spacing[0], ((i >> 1) & 1) * (dims[1] - 1) * spacing[1],
                (i & 1) * (dims[2] - 1) * spacing[2]) for i in range(8)]
    pu = [dot(p, u) for p in corners]
    pv = [dot(p, v) for p in corners]
    pd = [dot(p, d) for p in corners]
    ps = min(spacing) / scale
    width = max(1, math.ceil((max(pu) - min(pu)) / ps - 1e-9))
    height = max(1, math.ceil((max(pv) - min(pv)) / ps - 1e-9))
    ou = min(pu) - 0.5 * (width * ps - (max(pu) - min(pu)))
    ov = min(pv) - 0.5 * (height * ps - (max(pv) - min(pv)))
    return dict(d=d, u=u, v=v, pixel_size=ps, width=width, height=height, origin_u=ou, origin_v=ov,
                dmin=min(pd), dmax=max(pd))


def set_vtk_camera(renderer, cam):
    cu = cam["origin_u"] + 0.5 * cam["width"] * cam["pixel_size"]
    cv = cam["origin_v"] + 0.5 * cam["height"] * cam["pixel_size"]
    cd = 0.5 * (cam["dmin"] + cam["dmax"])
    d, u, v = cam["d"], cam["u"], cam["v"]
    focal = tuple(cu * u[i] + cv * v[i] + cd * d[i] for i in range(3))
    depth = cam["dmax"] - cam["dmin"]
    dist = depth + 10.0
    c = renderer.GetActiveCamera()
    c.ParallelProjectionOn()
    c.SetFocalPoint(*focal)
    c.SetPosition(*(focal[i] - dist * d[i] for i in range(3)))
    c.SetViewUp(-v[0], -v[1], -v[2])
    c.SetParallelScale(0.5 * cam["height"] * cam["pixel_size"])
    c.SetClippingRange(max(1e-3, dist - 0.5 * depth - 1.0), dist + 0.5 * depth + 1.0)


def normalized(a):
    n = math.sqrt(dot(a, a))
    return tuple(c / n for c in a)


def make_perspective_camera(dims, spacing, eye, look_at, fov=40.0, near=None, size=None):
    """The perspective camera of render/camera/camera.h's ViewSpec: d = normalize(look_at - eye), u
    and v as make_camera's; the ray through image point (x, y) leaves the eye along
    d + s (x - W/2) u + s (y - H/2) v with s = 2 tan(fov / 2) / H, which is VTK's perspective
    projection with view angle fov (vertical), view up -v and a W x H window. Only depths
    (p - eye).d >= near are drawn (default 1/1000 of the box's diagonal): VTK's near clipping plane."""
    d = normalized(tuple(look_at[i] - eye[i] for i in range(3)))
    up = (0.0, 0.0, 1.0)
    if math.sqrt(dot(cross(d, up), cross(d, up))) < 1e-6:
        up = (0.0, 1.0, 0.0)
    u = normalized(cross(d, up))
    v = cross(d, u)
    box = [(dims[a] - 1) * spacing[a] for a in range(3)]
    near = near if near else 1e-3 * math.sqrt(dot(box, box))
    corners = [(((i >> 2) & 1) * box[0], ((i >> 1) & 1) * box[1], (i & 1) * box[2]) for i in range(8)]
    far = max(dot(tuple(p[i] - eye[i] for i in range(3)), d) for p in corners)
    width, height = size or (512, 512)
    return dict(perspective=True, d=d, u=u, v=v, eye=tuple(eye), look_at=tuple(look_at), fov=fov, near=near,
                far=max(far + 1.0, 2 * near), width=width, height=height)


def set_vtk_perspective(renderer, cam):
    """The camera, and the headlight made a point light at the eye: the reference's headlight lights
    each ray's hit from the ray's own direction (render/shading.h with d the ray's), which a
    directional light along the camera's axis would not. VTK shades a point light's highlight
    with Phong's reflection vector, (r.v)^p = cos(2 theta)^p for a light at the eye, where
    isoplane's Blinn-Phong gives (n.h)^24 = cos(theta)^24; both are 1 - 12 theta^2 to second order
    for p = 24 / 4, so the actors' specular power becomes SHININESS / 4 (measured on the 64^3
    sphere: 32.7 dB against the reference with 24, 45.6 dB with 6; eye inside 21.0 and 56.7 dB)."""
    light = renderer.GetLights().GetItemAsObject(0)
    light.SetPositional(1)
    light.SetConeAngle(180)
    actors = renderer.GetActors()
    actors.InitTraversal()
    for _ in range(actors.GetNumberOfItems()):
        actors.GetNextActor().GetProperty().SetSpecularPower(SHININESS / 4)
    c = renderer.GetActiveCamera()
    c.ParallelProjectionOff()
    c.SetPosition(*cam["eye"])
    c.SetFocalPoint(*cam["look_at"])
    c.SetViewUp(*(-x for x in cam["v"]))
    c.UseHorizontalViewAngleOff()
    c.SetViewAngle(cam["fov"])
    c.SetClippingRange(cam["near"], cam["far"])


def kept_planes(clip, crop, spacing):
    """vtkPlanes for the mapper's clipping (VTK keeps the side a plane's normal points to): each
    clip plane (nx, ny, nz, d) keeps n.p <= d; the crop box ((x0, x1), (y0, y1), (z0, z1)), in
    sample indices, keeps index * spacing between its ends on each axis. OpenGL clips by 6 planes."""
    planes = []
    for nx, ny, nz, dd in clip or ():
        n2 = nx * nx + ny * ny + nz * nz
        plane = vtk.vtkPlane()
        plane.SetNormal(-nx, -ny, -nz)
        plane.SetOrigin(dd * nx / n2, dd * ny / n2, dd * nz / n2)
        planes.append(plane)
    for axis, (lo, hi) in enumerate(crop or ()):
        for end, sign in ((lo, 1.0), (hi, -1.0)):
            normal, origin = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
            normal[axis], origin[axis] = sign, end * spacing[axis]
            plane = vtk.vtkPlane()
            plane.SetNormal(*normal)
            plane.SetOrigin(*origin)
            planes.append(plane)
    if len(planes) > 6:
        raise SystemExit(f"vtk_peer.py: {len(planes)} clipping planes (clip planes + 6 for a crop box); "
                         "VTK's OpenGL mapper takes at most 6.")
    return planes


def job_layers(job):
    """[(iso, opacity, colour)] of the job: its surfaces ([iso] or [iso, opacity[, [r, g, b]]] each),
    or its iso, opaque, in the default colour."""
    if not job.get("surfaces"):
        return [(float(job["iso"]), 1.0, SURFACE)]
    out = []
    for layer in job["surfaces"]:
        layer = layer if isinstance(layer, (list, tuple)) else [layer]
        out.append((float(layer[0]), float(layer[1]) if len(layer) > 1 else 1.0,
                    tuple(layer[2]) if len(layer) > 2 else SURFACE))
    return out


def scene_renderer(meshes, layers, cull, planes, max_peels):
    """The meshes' actors (one per layer) and, when a layer is translucent, depth peeling as
    ParaView sets it up: SetUseDepthPeeling, at most max_peels peels, occlusion ratio 0 (peel until
    nothing is left, up to the maximum)."""
    renderer = headlit_renderer()
    for mesh, (_, opacity, color) in zip(meshes, layers):
        add_mesh_actor(renderer, mesh, cull, color, opacity, planes)
    if any(opacity < 1 for _, opacity, _ in layers):
        renderer.SetUseDepthPeeling(1)
        renderer.SetMaximumNumberOfPeels(max_peels)
        renderer.SetOcclusionRatio(0.0)
    return renderer


# ---- image output ------------------------------------------------------------------------------
def write_atomic(path, data):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def read_framebuffer(window, width, height):
    """Premultiplied float RGBA, row 0 at the top (VTK's row 0 is the bottom)."""
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(window)
    w2i.SetInputBufferTypeToRGBA()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    out = w2i.GetOutput()
    arr = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(height, width, 4)
    return np.ascontiguousarray(arr[::-1]).astype(np.float32) / 255.0


def write_raw(path, rgba):
    h, w, _ = rgba.shape
    write_atomic(path, b"IPRGBA32" + struct.pack("<III", w, h, 0) + rgba.astype("<f4").tobytes())


def write_png(path, rgba):
    """Straight-alpha 8-bit PNG, as isoplane's writer stores it."""
    import zlib
    h, w, _ = rgba.shape
    a = rgba[:, :, 3:4]
    straight = np.where(a > 0, rgba[:, :, :3] / np.maximum(a, 1e-12), 0.0)
    px = np.concatenate([straight, a], axis=2)
    px = np.clip(np.floor(px * 255.0 + 0.5), 0, 255).astype(np.uint8)
    rows = b"".join(b"\x00" + px[y].tobytes() for y in range(h))

    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b""))
    write_atomic(path, data)


# ---- one scene ---------------------------------------------------------------------------------
def extract_flying_edges(image, iso, threads):
    """vtkFlyingEdges3D's mesh of image at iso with point normals, on threads SMP threads, and the
    seconds its Update() took."""
    vtk.vtkSMPTools.Initialize(threads)
    fe = vtk.vtkFlyingEdges3D()
    fe.SetInputData(image)
    fe.SetValue(0, iso)
    fe.ComputeNormalsOn()
    fe.ComputeScalarsOff()
    fe.ComputeGradientsOff()
    t0 = time.perf_counter()
    fe.Update()
    return fe.GetOutput(), time.perf_counter() - t0


def headlit_renderer():
    """An empty renderer with isorender's light: one white headlight over a transparent black background."""
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    renderer.SetBackgroundAlpha(0.0)
    renderer.AutomaticLightCreationOff()
    light = vtk.vtkLight()
    light.SetLightTypeToHeadlight()
    light.SetColor(1, 1, 1)
    light.SetIntensity(1.0)
    renderer.AddLight(light)
    return renderer


def add_mesh_actor(renderer, mesh, cull, color=SURFACE, opacity=1.0, planes=()):
    """The mesh with isorender's material in colour, at opacity, clipped by the vtkPlanes given."""
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(mesh)
    mapper.ScalarVisibilityOff()
    for plane in planes:
        mapper.AddClippingPlane(plane)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.SetColor(*color)
    prop.SetAmbientColor(*color)
    prop.SetDiffuseColor(*color)
    prop.SetSpecularColor(1, 1, 1)
    prop.SetAmbient(AMBIENT)
    prop.SetDiffuse(DIFFUSE)
    prop.SetSpecular(SPECULAR)
    prop.SetSpecularPower(SHININESS)
    prop.SetInterpolationToPhong()
    prop.SetOpacity(opacity)
    # isorender culls back faces (and the report's reference is --front-only); Flying Edges
    # winds its triangles so that the front faces the lower values, i.e. the outside of a
    # bright object (checked: culling keeps the whole sphere).
    prop.SetBackfaceCulling(1 if cull else 0)
    renderer.AddActor(actor)


def make_renderer(mesh, cull):
    """A renderer of the mesh with isorender's lighting and material (see the module's docstring)."""
    renderer = headlit_renderer()
    add_mesh_actor(renderer, mesh, cull)
    return renderer


class Peer:
    def __init__(self, multisamples, cull=True):
        self.cull = cull
        self.window = vtk.vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetMultiSamples(multisamples)
        self.window.SetAlphaBitPlanes(1)
        self.multisamples = multisamples
        self.volumes = {}

    def volume(self, spec):
        if spec not in self.volumes:
            self.volumes.clear()  # one volume at a time keeps memory bounded
            arr, spacing = load_volume(spec)
            self.volumes[spec] = (to_image_data(arr, spacing), arr.shape[::-1], spacing)
        return self.volumes[spec]

    def run(self, job):
        image, dims, spacing = self.volume(job["input"])
        threads = int(job.get("threads", 2))
        layers = job_layers(job)
        meshes, extract_s = [], 0.0
        cpu0 = time.process_time()  # CPU of every thread of the process (llvmpipe's too)
        for iso, _, _ in layers:
            mesh, seconds = extract_flying_edges(image, iso, threads)
            meshes.append(mesh)
            extract_s += seconds
        extract_cpu_s = time.process_time() - cpu0

        cull = job.get("cull", self.cull)
        renderer = scene_renderer(meshes, layers, cull, kept_planes(job.get("clip"), job.get("crop"), spacing),
                                  int(job.get("max_peels", 4)))
        if job.get("eye"):
            cam = make_perspective_camera(dims, spacing, job["eye"], job["look_at"], float(job.get("fov", 40.0)),
                                          job.get("near"), job.get("size"))
            set_vtk_perspective(renderer, cam)
        else:
            cam = make_camera(dims, spacing, job.get("view"), job.get("view_dir"), float(job.get("scale", 1.0)))
            set_vtk_camera(renderer, cam)

        for r in list(self.window.GetRenderers()):
            self.window.RemoveRenderer(r)
        self.window.AddRenderer(renderer)
        self.window.SetSize(cam["width"], cam["height"])
        t0, cpu0 = time.perf_counter(), time.process_time()
        self.window.Render()
        first_render_s, first_render_cpu_s = time.perf_counter() - t0, time.process_time() - cpu0
        steady, steady_cpu = [], []
        for _ in range(int(job.get("runs", 3))):
            renderer.GetActiveCamera().Modified()
            t0, cpu0 = time.perf_counter(), time.process_time()
            self.window.Render()
            steady.append(time.perf_counter() - t0)
            steady_cpu.append(time.process_time() - cpu0)
        size = self.window.GetSize()
        if tuple(size) != (cam["width"], cam["height"]):
            raise SystemExit(f"vtk_peer.py: the window is {size[0]}x{size[1]}, not "
                             f"{cam['width']}x{cam['height']} (Xvfb screen too small?).")
        rgba = read_framebuffer(self.window, cam["width"], cam["height"])
        if job.get("png"):
            write_png(job["png"], rgba)
        if job.get("raw"):
            write_raw(job["raw"], rgba)
        result = dict(input=job["input"], extract_s=extract_s,
                      first_render_s=first_render_s,
                      steady_render_s=statistics.median(steady) if steady else None,
                      extract_cpu_s=extract_cpu_s, first_render_cpu_s=first_render_cpu_s,
                      steady_render_cpu_s=statistics.median(steady_cpu) if steady_cpu else None,
                      triangles=sum(m.GetNumberOfPolys() for m in meshes), width=cam["width"], height=cam["height"],
                      threads=threads, smp_backend=vtk.vtkSMPTools.GetBackend(),
                      multisamples=self.multisamples, backface_culling=bool(cull),
                      vtk_version=vtk.vtkVersion.GetVTKVersion())
        if job.get("surfaces"):
            result["surfaces"] = [list(layer[:2]) + [list(layer[2])] for layer in layers]
            result["depth_peeling"] = bool(renderer.GetUseDepthPeeling())
            result["max_peels"] = renderer.GetMaximumNumberOfPeels()
        else:
            result["iso"] = float(job["iso"])
        for key in ("tag", "view", "view_dir", "scale", "clip", "crop", "eye", "look_at", "fov", "near"):
            if key in job:
                result[key] = job[key]
        self.window.RemoveRenderer(renderer)
        return result


def parse_triple(text, n):
    vals = [float(x) for x in text.split(",")]
    if len(vals) != n:
        raise argparse.ArgumentTypeError(f"expected {n} comma-separated numbers, got '{text}'")
    return vals


def parse_surface(text):
    vals = [float(x) for x in text.split(",")]
    if len(vals) not in (1, 2, 5) or (len(vals) > 1 and not 0 < vals[1] <= 1):
        raise argparse.ArgumentTypeError(f"expected ISO[,OPACITY[,R,G,B]] with OPACITY in (0, 1], got '{text}'")
    return [vals[0], vals[1] if len(vals) > 1 else 1.0] + ([vals[2:5]] if len(vals) == 5 else [])


def parse_crop(text):
    try:
        box = [[float(x) for x in axis.split(":")] for axis in text.split(",")]
    except ValueError:
        box = []
    if len(box) != 3 or any(len(r) != 2 or not 0 <= r[0] < r[1] for r in box):
        raise argparse.ArgumentTypeError(f"expected X0:X1,Y0:Y1,Z0:Z1 with 0 <= LO < HI, got '{text}'")
    return box


def parse_size(text):
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, got '{text}'")
    return [w, h]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input", nargs="?", help="builtin:sphere[:N], builtin:marschner-lobb[:N] or a .nhdr file")
    ap.add_argument("--iso", type=float)
    ap.add_argument("--view", type=lambda s: parse_triple(s, 2))
    ap.add_argument("--view-dir", type=lambda s: parse_triple(s, 3))
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--runs", type=int, default=3, help="steady renders after the first")
    ap.add_argument("--multisamples", type=int, default=0, help="MSAA samples per pixel (0: none)")
    ap.add_argument("--no-cull", action="store_true",
                    help="draw back faces too (VTK's default); by default they are culled, like isorender")
    ap.add_argument("--no-warmup", action="store_true",
                    help="do not draw a small scene first (shader compilation then counts in the first render)")
    ap.add_argument("--surface", action="append", type=parse_surface,
                    help="ISO[,OPACITY[,R,G,B]] as isorender's, repeatable, instead of --iso: one Flying Edges mesh each")
    ap.add_argument("--max-peels", type=int, default=4, help="depth peels for translucent layers (default 4, ParaView's)")
    ap.add_argument("--clip", action="append", type=lambda s: parse_triple(s, 4), help="NX,NY,NZ,D: keep n.p <= D")
    ap.add_argument("--crop", type=parse_crop, help="X0:X1,Y0:Y1,Z0:Z1 in sample indices")
    ap.add_argument("--eye", type=lambda s: parse_triple(s, 3), help="a perspective camera (with --look-at)")
    ap.add_argument("--look-at", type=lambda s: parse_triple(s, 3))
    ap.add_argument("--fov", type=float, default=40.0, help="full vertical angle in degrees (default 40)")
    ap.add_argument("--near", type=float, help="near plane depth (default 1/1000 of the box's diagonal)")
    ap.add_argument("--size", type=parse_size, help="WxH of a perspective image (default 512x512)")
    ap.add_argument("-o", dest="png")
    ap.add_argument("--raw-out", dest="raw")
    ap.add_argument("--jobs", help="JSON file: a list of scenes (keys as the options)")
    args = ap.parse_args()

    if args.jobs:
        with open(args.jobs) as f:
            jobs = json.load(f)
    else:
        if not args.input or (args.iso is None) == (not args.surface):
            ap.error("INPUT and --iso or --surface (not both) are required (or --jobs FILE)")
        if (args.eye is None) != (args.look_at is None):
            ap.error("--eye and --look-at go together")
        job = dict(input=args.input, iso=args.iso, scale=args.scale, threads=args.threads, runs=args.runs,
                   png=args.png, raw=args.raw, max_peels=args.max_peels)
        for key in ("surface", "clip", "crop", "eye", "look_at", "near", "size"):
            if getattr(args, key) is not None:
                job["surfaces" if key == "surface" else key] = getattr(args, key)
        if args.eye is not None:
            job["fov"] = args.fov
        if args.view_dir:
            job["view_dir"] = args.view_dir
        elif args.eye is None:
            job["view"] = args.view or [30.0, 20.0]
        jobs = [job]

    peer = Peer(args.multisamples, cull=not args.no_cull)
    if not args.no_warmup:
        # Shader compilation and the first X round trips happen once per process; keep them out of
        # the first scene's first render.
        peer.run(dict(input="builtin:sphere:16", iso=127.5, view=[30, 20], threads=1, runs=0))
        if any(job.get("surfaces") for job in jobs):  # and the depth peeling shaders
            peer.run(dict(input="builtin:sphere:16", surfaces=[[100, 0.5], [150, 1]], view=[30, 20], threads=1,
                          runs=0))
        peer.volumes.clear()
    for job in jobs:
        print(json.dumps(peer.run(job)), flush=True)


if __name__ == "__main__":
    main()
