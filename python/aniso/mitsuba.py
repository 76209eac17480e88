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
``roughconductor``.

Parameters (unset ones take the registry's defaults):

- the model: ``a``, ``b``, ``c`` (``aniso_takagi``), ``p``, ``q``, ``r`` (``aniso_ohira``) or
  ``alpha_u``, ``alpha_v`` (``aniso_ggx``; ``alpha`` sets both, as for ``roughconductor``);
- the Fresnel term, at most one of:

  - ``material``, as for ``roughconductor``: a preset (``aluminium``, ``steel``, ``chrome``,
    ``gold``, ``copper``, ``silver``, ``titanium``, ``nickel``, ``brass``) or Mitsuba's
    chemical name of one (``Al``, ``Ag``, ``Au``, ``Cu``, ``Cr``; ``Fe`` is steel, ``Ti``
    titanium, ``Ni`` nickel, ``CuZn`` brass): the exact conductor of its measured index of
    refraction (aniso's own RGB table, not Mitsuba's spectral files); ``none`` gives ``F = 1``;
  - ``eta`` and ``k``: the exact conductor of ``eta + i k`` (``k`` defaults to 1 as in
    ``roughconductor``);
  - ``metal``: the same as ``material``;
  - ``f0``: Schlick's approximation of ``F0``;

  ``F = 1`` when none is given (``material: 'none'``, ``roughconductor``'s default);
- ``specular_reflectance`` (default 1): a factor on ``f`` and the sample weight, as in
  ``roughconductor``;
- ``sample_visible`` (default true), as in ``roughconductor``: false draws ``aniso_takagi``'s
  facet normals with density ``D cos`` (the paper-exact sampler) instead of its visible
  normals; ``aniso_ggx`` always samples its visible normals;
- ``energy_compensation`` (default false): adds the lobe that keeps the energy of multiple
  scattering between facets (``aniso_takagi``, ``aniso_ggx``; ``aniso_ohira`` has no facets).

Colours (``eta``, ``k``, ``f0``, ``specular_reflectance``) are a float, a ``"r g b"`` string,
or an ``rgb`` value (``<rgb>`` in XML, ``{"type": "rgb", "value": [...]}`` or a
``ScalarColor3f`` in a dict), or a uniform ``spectrum``; textures are not supported. Bad values
raise ``ValueError`` naming the parameter.

``aniso_ggx`` is ``roughconductor`` with ``distribution: 'ggx'``, ``sample_visible: True``
and the same ``alpha_u`` (along ``s``), ``alpha_v``, ``eta``, ``k`` and
``specular_reflectance``, except for one choice: Smith's height-correlated
``G2 = 1 / (1 + Lambda(wi) + Lambda(wo))`` in place of Mitsuba's separable
``G1(wi) G1(wo)``. Its ``pdf`` is the same visible-normal density.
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


# Mitsuba's chemical names (``roughconductor``'s ``material``) of the presets aniso has.
_CHEMICAL = {
    "Al": "aluminium", "Ag": "silver", "Au": "gold", "Cu": "copper", "Cr": "chrome", "Fe": "steel",
    "Ti": "titanium", "Ni": "nickel", "CuZn": "brass",
}


def _colour(props, key):
    """A colour parameter as a float or three floats: a number, a ``"r g b"`` string, an RGB
    value or a uniform spectrum."""
    value = props[key]
    if isinstance(value, str):
        try:
            numbers = tuple(float(x) for x in value.replace(",", " ").split())
        except ValueError:
            numbers = ()
        if len(numbers) not in (1, 3):
            raise ValueError(f"`{key}` must be a float or \"r g b\", got {value!r}")
        return numbers[0] if len(numbers) == 1 else numbers
    if hasattr(value, "is_uniform"):  # mitsuba.Properties.Spectrum
        if not value.is_uniform():
            raise ValueError(f"`{key}`: only a uniform spectrum (or a float or rgb value) is supported")
        return float(value.values[0])
    try:
        return float(value)
    except TypeError:
        pass
    try:
        numbers = tuple(float(x) for x in value)
    except TypeError:
        raise ValueError(f"`{key}` must be a float, \"r g b\" or an rgb value, not {type(value).__name__}") from None
    if len(numbers) != 3:
        raise ValueError(f"`{key}` must have three components, got {len(numbers)}")
    return numbers


def _metal(props, key):
    name = str(props[key])
    metal = _CHEMICAL.get(name, name)
    if metal not in aniso.METAL_IOR:
        known = ", ".join(list(aniso.METAL_IOR) + list(_CHEMICAL))
        raise ValueError(f"`{key}`: unknown material `{name}` (expected none or one of {known})")
    return aniso.Fresnel.metal(metal)


def _fresnel(props):
    """The Fresnel term of ``material``, ``eta`` and ``k``, ``metal`` or ``f0``."""
    ior = "eta" in props or "k" in props
    material = str(props["material"]) if "material" in props else None
    given = [key for key in ("metal", "f0") if key in props]
    given += ["material"] if material is not None and not (material == "none" and ior) else []
    given += ["eta/k"] if ior else []
    if len(given) > 1:
        raise ValueError(f"give only one of `material`, `eta` (with `k`), `metal` or `f0`; got {', '.join(given)}")
    if ior:
        if "eta" not in props:
            raise ValueError("`k` needs `eta` (aniso's conductors need eta > 0)")
        return aniso.Fresnel.conductor(_colour(props, "eta"), _colour(props, "k") if "k" in props else 1.0)
    if material == "none":
        return aniso.Fresnel.schlick(1.0)
    if material is not None:
        return _metal(props, "material")
    if "metal" in props:
        return _metal(props, "metal")
    if "f0" in props:
        return aniso.Fresnel.schlick(_colour(props, "f0"))
    return aniso.Fresnel.schlick(1.0)


def _specular_reflectance(props):
    """``specular_reflectance`` as a float32 RGB factor, or ``None`` for 1."""
    if "specular_reflectance" not in props:
        return None
    value = np.broadcast_to(np.asarray(_colour(props, "specular_reflectance"), dtype=np.float64), (3,))
    if not np.all(np.isfinite(value) & (value >= 0)):
        raise ValueError(f"`specular_reflectance` must be finite and >= 0, got {value.tolist()}")
    return None if np.all(value == 1) else value.astype(np.float32)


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
            self.fresnel = _fresnel(props)
            self.reflectance = _specular_reflectance(props)
            sample_visible = bool(props.get("sample_visible", True))
            compensation = bool(props.get("energy_compensation", False))
            self.bsdf = aniso.Bsdf.with_fresnel(model(*self.parameters), self.fresnel, sample_visible, compensation)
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
            if self.reflectance is not None:
                weight = weight * self.reflectance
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
            if self.reflectance is not None:
                f = f * self.reflectance
            pdf = self.bsdf.pdf(normal, tangent, light, view)
            return dr.select(active, mi.Color3f(f.T), 0.0), dr.select(active, mi.Float(pdf), 0.0)

        def traverse(self, callback):
            pass

        def to_string(self):
            reflectance = "" if self.reflectance is None else f", specular_reflectance={self.reflectance.tolist()}"
            return f"{self.name}{self.parameters}[{self.fresnel!r}{reflectance}]"

    for name in _PARAMETERS:
        mi.register_bsdf(name, lambda props, name=name: AnisoBsdf(props, name))
