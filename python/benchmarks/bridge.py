"""The cost per sample of the Mitsuba bridge: a wavefront of BSDF samples and evaluations
through the aniso_takagi plugin (Dr.Jit arrays to numpy, the aniso batch, back) against the
same batch called on numpy arrays directly.

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so python python/benchmarks/bridge.py
"""

import os
import time

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")

import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402
import numpy as np  # noqa: E402

mi.set_variant("llvm_ad_rgb")
import aniso  # noqa: E402
import aniso.mitsuba  # noqa: E402

aniso.mitsuba.register()


def best(f, repeat=7):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main(n=1 << 16):
    rng = np.random.default_rng(1)
    view = np.array([0.4, 0.1, 0.9], dtype=np.float32)
    u = rng.random((n, 2)).astype(np.float32)
    bsdf = aniso.Bsdf.conductor(aniso.Microfacet(1, 4, 40), "steel")
    direct_sample = best(lambda: bsdf.sample([0, 0, 1], [1, 0, 0], view, u))
    light, _, _ = bsdf.sample([0, 0, 1], [1, 0, 0], view, u)
    direct_eval = best(lambda: (bsdf.eval([0, 0, 1], [1, 0, 0], light, view), bsdf.pdf([0, 0, 1], [1, 0, 0], light, view)))

    plugin = mi.load_dict({"type": "aniso_takagi", "a": 1.0, "b": 4.0, "c": 40.0, "metal": "steel"})
    si = dr.zeros(mi.SurfaceInteraction3f, n)
    si.wi = mi.Vector3f(*(float(x) for x in view / np.linalg.norm(view)))
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    s1, s2 = mi.Float(u[:, 0]), mi.Point2f(u[:, 0], u[:, 1])
    ctx = mi.BSDFContext()

    def through_mitsuba_sample():
        bs, weight = plugin.sample(ctx, si, s1, s2)
        dr.eval(bs, weight)

    wo = mi.Vector3f(light.T)

    def through_mitsuba_eval():
        value, pdf = plugin.eval_pdf(ctx, si, wo)
        dr.eval(value, pdf)

    bridge_sample, bridge_eval = best(through_mitsuba_sample), best(through_mitsuba_eval)
    per = lambda t: t / n * 1e9  # noqa: E731
    print(f"wavefront of {n} samples")
    print(f"sample: direct {per(direct_sample):.0f} ns, through Mitsuba {per(bridge_sample):.0f} ns per sample")
    print(f"eval+pdf: direct {per(direct_eval):.0f} ns, through Mitsuba {per(bridge_eval):.0f} ns per sample")


if __name__ == "__main__":
    main()
