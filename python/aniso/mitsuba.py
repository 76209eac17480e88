"""aniso's BSDFs as Mitsuba 3 plugins: ``aniso_takagi``, ``aniso_ohira`` and ``aniso_ggx``.

Call :func:`register` after ``mitsuba.set_variant("llvm_ad_rgb")`` (the variant this is
tested with; any LLVM or CUDA RGB variant should work, the scalar variants would call Python
per lane and are not supported). On Debian 12, Mitsuba's LLVM backend needs Debian's
``libllvm19`` (``libllvm15`` miscompiles some kernels): set
``DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so`` before importing mitsuba.

Each call of ``sample``, ``eval``, ``pdf`` or ``eval_pdf`` takes the whole wavefront to numpy
and through one aniso batch (no per-lane Python), so Dr.Jit's symbolic loops and calls are
turned off by :func:`register` (wavefront mode): the rendering loop is evaluated per bounce.

The brush tangent is the shading frame's first axis (``si.sh_frame.s``), so Mitsuba's UV
parameterization (or an ``anisotropic``-style frame) decides the brush direction, as for
``roughconductor``. Parameters: ``a``, ``b``, ``c`` (``aniso_takagi``), ``p``, ``q``, ``r``
(``aniso_ohira``) or ``alpha_u``, ``alpha_v`` (``aniso_ggx``; ``alpha`` sets both, as for
``roughconductor``), and ``metal`` (aluminium, steel, chrome, gold, copper) or ``f0`` (a float
or ``"r g b"``); unset parameters take the registry's defaults.

``aniso_ggx`` is ``roughconductor`` with ``distribution: 'ggx'``, ``sample_visible: True``
and the same ``alpha_u`` (along ``s``) and ``alpha_v``, except for two choices: Smith's
height-correlated ``G2 = 1 / (1 + Lambda(wi) + Lambda(wo))`` in place of Mitsuba's separable
``G1(wi) G1(wo)``, and Schlick's Fresnel of ``F0`` in place of a complex index of refraction.
Its ``pdf`` is the same visible-normal density.
"""

from __future__ import annotations

import numpy as np

import aniso

# Each plugin's parameter names, their defaults (as documented in docs/python.md) and the model class.
_PARAMETERS = {
    "aniso_takagi": (("a", "b", "c"), (1.0, 4.0, 40.0), aniso.Takagi),
    "aniso_ohira": (("p", "q", "r"), (1.0, 4.0, 40.0), aniso.Ohira),
    "aniso_ggx": (("alpha_u", "alpha_v"), (0.05, 0.3), aniso.Ggx),
}


def _parameters(props, name):
    keys, defaults, _ = _PARAMETERS[name]
    if name == "aniso_ggx" and "alpha" in props:
        defaults = (float(props["alpha"]),) * 2
    return tuple(float(props.get(key, default)) for key, default in zip(keys, defaults))


def _f0(props):
    if "metal" in props:
        return str(props["metal"])
    if "f0" in props:
        value = props["f0"]
        if isinstance(value, str):
            return tuple(float(x) for x in value.replace(",", " ").split())
        try:
            return (float(value),) * 3
        except TypeError:
            return tuple(float(x) for x in value)
    return (1.0, 1.0, 1.0)


def register() -> None:
    """Registers ``aniso_takagi``, ``aniso_ohira`` and ``aniso_ggx`` with ``mitsuba.register_bsdf`` and
    switches Dr.Jit to wavefront mode (see the module docstring)."""
    import drjit as dr
    import mitsuba as mi

    dr.set_flag(dr.JitFlag.SymbolicLoops, False)
    dr.set_flag(dr.JitFlag.SymbolicCalls, False)
    dr.set_flag(dr.JitFlag.SymbolicConditionals, False)

    def vectors(v):
        """A Mitsuba 3-vector wavefront as an ``(n, 3)`` float32 array."""
        return np.ascontiguousarray(np.array(v, dtype=np.float32).reshape(3, -1).T)

    class AnisoBsdf(mi.BSDF):
        def __init__(self, props, name):
            mi.BSDF.__init__(self, props)
            model = _PARAMETERS[name][2]
            self.name = name
            self.parameters = _parameters(props, name)
            self.bsdf = aniso.Bsdf.conductor(model(*self.parameters), _f0(props))
            flags = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide | mi.BSDFFlags.Anisotropic
            self.m_components = [flags]
            self.m_flags = flags

        def _frame(self, wi):
            n = vectors(wi)
            return n, np.array([0.0, 0.0, 1.0], dtype=np.float32), np.array([1.0, 0.0, 0.0], dtype=np.float32)

        def sample(self, ctx, si, sample1, sample2, active=True):
            view, normal, tangent = self._frame(si.wi)
            u = np.ascontiguousarray(np.array(sample2, dtype=np.float32).reshape(2, -1).T)
            light, pdf, weight = self.bsdf.sample(normal, tangent, view, u)
            ok = mi.Bool(pdf > 0) & active
            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = mi.Vector3f(light.T)
            bs.pdf = dr.select(ok, mi.Float(pdf), 0.0)
            bs.eta = 1.0
            bs.sampled_type = mi.UInt32(+mi.BSDFFlags.GlossyReflection)
            bs.sampled_component = mi.UInt32(0)
            return bs, dr.select(ok, mi.Color3f(weight.T), 0.0)

        def eval(self, ctx, si, wo, active=True):
            value, _ = self.eval_pdf(ctx, si, wo, active)
            return value

        def pdf(self, ctx, si, wo, active=True):
            _, pdf = self.eval_pdf(ctx, si, wo, active)
            return pdf

        def eval_pdf(self, ctx, si, wo, active=True):
            # Mitsuba's eval includes the cosine foreshortening: f |cos theta_o|.
            view, normal, tangent = self._frame(si.wi)
            light = vectors(wo)
            f = self.bsdf.eval(normal, tangent, light, view) * np.maximum(light[:, 2:3], 0.0)
            pdf = self.bsdf.pdf(normal, tangent, light, view)
            return dr.select(active, mi.Color3f(f.T), 0.0), dr.select(active, mi.Float(pdf), 0.0)

        def traverse(self, callback):
            pass

        def to_string(self):
            return f"{self.name}{self.parameters}"

    for name in _PARAMETERS:
        mi.register_bsdf(name, lambda props, name=name: AnisoBsdf(props, name))
