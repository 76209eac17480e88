"""The paper's brushed cylinder (figure 9) rendered by Mitsuba 3's path tracer with aniso's
Takagi BSDF: concentric scratches on the top, scratches around the side.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \\
        python python/examples/mitsuba_cylinder.py out/mitsuba_cylinder.png [size] [spp]

The brush direction is the shading frame's first axis: on Mitsuba's ``cylinder`` that is the
circumference (``dp/du``), so the side's scratches run around it; on its ``disk`` it is the
radius, so the top swaps ``a`` and ``b`` to put the sharp axis along the circles.
"""

import os
import sys

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")

import mitsuba as mi  # noqa: E402

mi.set_variant("llvm_ad_rgb")

import aniso.mitsuba  # noqa: E402

aniso.mitsuba.register()


def scene(size: int, spp: int) -> dict:
    steel = {"metal": "steel"}
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 4},
        "sensor": {
            "type": "perspective",
            "fov": 30,
            "to_world": mi.ScalarTransform4f().look_at(origin=[0.9, 3.2, 4.2], target=[0, 0.35, 0], up=[0, 1, 0]),
            "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "gaussian"}},
            "sampler": {"type": "independent", "sample_count": spp},
        },
        # A dim room and two rectangular softboxes.
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": 0.05}},
        "softbox_left": {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f().look_at(origin=[-2.5, 3.0, 1.0], target=[0, 0.5, 0], up=[0, 1, 0])
            @ mi.ScalarTransform4f().scale([1.2, 0.6, 1.0]),
            "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 8.0}},
        },
        "softbox_right": {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f().look_at(origin=[2.8, 2.2, -1.5], target=[0, 0.5, 0], up=[0, 1, 0])
            @ mi.ScalarTransform4f().scale([0.5, 1.4, 1.0]),
            "emitter": {"type": "area", "radiance": {"type": "rgb", "value": 6.0}},
        },
        "side": {
            "type": "cylinder",
            "p0": [0, 0, 0],
            "p1": [0, 1, 0],
            "radius": 1.0,
            "bsdf": {"type": "aniso_takagi", "a": 1.0, "b": 4.0, "c": 40.0, **steel},
        },
        "top": {
            "type": "disk",
            "to_world": mi.ScalarTransform4f().translate([0, 1, 0]) @ mi.ScalarTransform4f().rotate([1, 0, 0], -90),
            "bsdf": {"type": "aniso_takagi", "a": 4.0, "b": 1.0, "c": 40.0, **steel},
        },
        "floor": {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90) @ mi.ScalarTransform4f().scale(6.0),
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.3}},
        },
    }


def render(path: str, size: int = 256, spp: int = 64):
    image = mi.render(mi.load_dict(scene(size, spp)))
    mi.util.write_bitmap(path, image, write_async=False)
    return image


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "out/mitsuba_cylinder.png"
    size = int(sys.argv[2]) if len(sys.argv) > 2 else 256
    spp = int(sys.argv[3]) if len(sys.argv) > 3 else 64
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    render(out, size, spp)
    print(f"wrote {out}")
