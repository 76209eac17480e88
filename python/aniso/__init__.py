"""aniso: anisotropic reflection of brushed surfaces.

The two models of Takagi, Yokoi, Tsuruoka, Kimura and Miyake, "A study on anisotropic
reflection models": the paper's microfacet model (eq. 6-9, :class:`Takagi`, also named
:class:`Microfacet`) and Ohira's model (eq. 1-5, :class:`Ohira`), the colour equation (eq. 7,
:class:`Material`), brush tangent fields (:class:`Spun`, :class:`Spiral`, :class:`Linear`)
and every model as a physically based BSDF (:class:`Bsdf`), anisotropic GGX (:class:`Ggx`,
a BSDF only) among them, with a conductor's Fresnel term of any kind (:class:`Fresnel`),
and the fit between the models' BSDFs (:func:`fit`, :func:`openpbr`, :class:`Fit`).

Every function takes arrays of shape ``(..., 3)`` of float32 or float64 (broadcast against
each other, so a single vector may stand for all points) and returns ``(...)`` or
``(..., 3)`` float32 arrays. The work runs in the compiled core, on its SIMD kernels, with
the GIL released. Vectors need not be unit length; degenerate input gives 0, never NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple, Union

import numpy as np

from . import _aniso

__all__ = [
    "Takagi", "Microfacet", "Ohira", "Ggx", "Material", "Spun", "Spiral", "Linear", "Fresnel", "Bsdf", "METALS",
    "METAL_IOR", "Fit", "fit", "openpbr", "fit_residual", "FIT_TAKAGI_C", "FIT_OHIRA_R", "FIT_VIEWS", "__version__",
]
__version__: str = _aniso.__version__


def _checked(array, name: str, last: int) -> np.ndarray:
    """A float32 or float64 array of shape ``(..., last)``; a plain sequence (not an array)
    of numbers is read as float64."""
    if isinstance(array, np.ndarray):
        a = array
    else:
        try:
            a = np.asarray(array, dtype=np.float64)
        except (TypeError, ValueError) as error:
            raise TypeError(f"`{name}` must be an array of numbers: {error}") from error
    if a.dtype not in (np.float32, np.float64):
        raise TypeError(f"`{name}` must be float32 or float64, got {a.dtype}")
    if a.ndim == 0 or a.shape[-1] != last:
        raise TypeError(f"`{name}` must have shape (..., {last}), got {a.shape}")
    return a


def _rows(*arrays, names, extra=()):
    """Broadcast ``(..., 3)`` arrays (and the leading shapes in ``extra``) together; return the
    common leading shape and each array as a C-contiguous float32 ``(n, 3)`` array. Float32
    input that is already contiguous and of the full shape is not copied here."""
    checked = [_checked(array, name, 3) for array, name in zip(arrays, names)]
    try:
        lead = np.broadcast_shapes(*(a.shape[:-1] for a in checked), *extra)
    except ValueError as error:
        raise TypeError(f"shapes do not broadcast: {[a.shape for a in checked]} {list(extra)}") from error
    full = lead + (3,)
    flat = [np.ascontiguousarray(np.broadcast_to(a, full).reshape(-1, 3), dtype=np.float32) for a in checked]
    return lead, flat


def _scalars(a: np.ndarray, shape, name: str) -> np.ndarray:
    """``a`` broadcast to ``shape``, flat, C-contiguous float32."""
    return np.ascontiguousarray(np.broadcast_to(a, shape).reshape(-1), dtype=np.float32)


class _Model:
    _model: "_aniso.Model"

    def eval(self, normal, tangent, light, view) -> np.ndarray:
        """The specular factor at each point: shape ``(...)``."""
        shape, (n, t, l, v) = _rows(normal, tangent, light, view, names=("normal", "tangent", "light", "view"))
        return self._model._eval((n, t, l, v)).reshape(shape)

    @property
    def parameters(self) -> Tuple[float, ...]:
        """The parameters in the registry's order (three semi-axes, or GGX's two roughnesses)."""
        return tuple(self._model.parameters)

    def __repr__(self) -> str:
        return f"{type(self).__name__}{self.parameters}"


class Takagi(_Model):
    """The paper's microfacet model (section 3, eq. 6-9), registered as ``takagi`` (alias
    ``microfacet``; :class:`Microfacet` is the same class).

    The share of facets facing the half vector ``H = normalize(L + E)`` is ``phi(H)``, the
    chord along ``H`` of the ellipsoid ``u^2/a^2 + v^2/b^2 + (w - c)^2/c^2 = 1`` tangent to the
    surface: ``a`` along the scratches, ``b`` across them, ``c`` along the normal (eq. 6);
    ``phi = 0`` where ``h_w <= 0`` (appendix eq. 32-33). The paper's regime is
    ``0 < a <= b <= c``; its figures use ``a = 1, b = 4, c = 40`` (figure 26).

    Raises ``ValueError`` naming the parameter when one is not finite and > 0.
    """

    def __init__(self, a: float, b: float, c: float) -> None:
        self._model = _aniso.Model.microfacet(float(a), float(b), float(c))

    def eval(self, normal, tangent, light, view) -> np.ndarray:
        """``phi(H)`` of eq. 9 at each point, shape ``(...)``; no hemisphere masking."""
        return super().eval(normal, tangent, light, view)


Microfacet = Takagi
"""The earlier name of :class:`Takagi`: the same class."""


class Ohira(_Model):
    """Ohira's model (section 2, eq. 1-5): an ellipsoid lobe about the mirror direction.

    ``R = 2(N.L)N - L`` (eq. 1); in the frame ``W = R``, ``V = W x M``, ``U = V x W`` (eq.
    3-4) the intensity towards the eye is the chord along ``E`` of
    ``u^2/p^2 + v^2/q^2 + (w - r)^2/r^2 = 1`` (eq. 5).
    """

    def __init__(self, p: float, q: float, r: float) -> None:
        self._model = _aniso.Model.ohira(float(p), float(q), float(r))

    @classmethod
    def matched_to(cls, microfacet: Takagi) -> "Ohira":
        """The lobe with the microfacet model's angular widths: ``(p, q, r) = (a, b, c/2)``."""
        self = cls.__new__(cls)
        self._model = _aniso.Model.ohira_matched_to(microfacet._model)
        return self


class Ggx(_Model):
    """Anisotropic GGX (Trowbridge-Reitz), for comparison with the paper's models (beyond the
    paper), as Mitsuba 3's ``roughconductor`` and pbrt-v4 define it: ``alpha_u`` is the
    roughness along the scratches (the tangent), ``alpha_v`` across them;
    ``D(h) = 1 / (pi alpha_u alpha_v (h_u^2/alpha_u^2 + h_v^2/alpha_v^2 + h_w^2)^2)`` with
    Smith's height-correlated ``G2 = 1 / (1 + Lambda(L) + Lambda(E))`` and visible-normal
    sampling in :class:`Bsdf`.

    A BSDF only: it has no local-shading form of eq. 7, so :meth:`eval` and :class:`Material`
    raise ``ValueError``. Raises ``ValueError`` naming the parameter when one is not finite
    and within ``[0.001, 2]``.
    """

    def __init__(self, alpha_u: float, alpha_v: float) -> None:
        self._model = _aniso.Model.ggx(float(alpha_u), float(alpha_v))

    def eval(self, normal, tangent, light, view) -> np.ndarray:
        """Always raises ``ValueError``: GGX has no local-shading form; use :class:`Bsdf`."""
        return super().eval(normal, tangent, light, view)


class Material:
    """The colour equation, eq. 7: ``C = (d + k_d cos(theta)) (C_d + k phi(H) C_s)``.

    Build with :meth:`metal` or :meth:`plastic`; the specular term counts only where the light
    and the eye are above the surface.
    """

    def __init__(self, inner: "_aniso.Material") -> None:
        self._material = inner

    @classmethod
    def metal(cls, colour, model: _Model) -> "Material":
        """The paper's metal: no diffuse colour, ``C_s = colour``."""
        return cls(_aniso.Material.metal(tuple(float(c) for c in colour), model._model))

    @classmethod
    def plastic(cls, colour, model: _Model) -> "Material":
        """The paper's plastic: ``C_d = colour``, ``C_s`` white."""
        return cls(_aniso.Material.plastic(tuple(float(c) for c in colour), model._model))

    def shade(self, normal, tangent, light, view) -> np.ndarray:
        """Linear RGB at each point, shape ``(..., 3)``."""
        shape, (n, t, l, v) = _rows(normal, tangent, light, view, names=("normal", "tangent", "light", "view"))
        return self._material._shade((n, t, l, v)).reshape(shape + (3,))


class _Field:
    _field: "_aniso.Field"

    def tangents(self, positions, normals) -> np.ndarray:
        """Unit tangents along the scratches in each point's tangent plane, ``(..., 3)``
        (zero where the field has no direction, as on a spin axis)."""
        shape, (p, n) = _rows(positions, normals, names=("positions", "normals"))
        return self._field._tangents(p, n).reshape(shape + (3,))


class Spun(_Field):
    """Scratches in circles about the line through ``centre`` along ``axis`` (stereo knobs)."""

    def __init__(self, centre, axis) -> None:
        self._field = _aniso.Field.spun(tuple(map(float, centre)), tuple(map(float, axis)))


class Spiral(_Field):
    """Record grooves: an Archimedean spiral about an axis gaining ``pitch`` per turn."""

    def __init__(self, centre, axis, pitch: float) -> None:
        self._field = _aniso.Field.spiral(tuple(map(float, centre)), tuple(map(float, axis)), float(pitch))


class Linear(_Field):
    """Straight scratches along ``direction``."""

    def __init__(self, direction) -> None:
        self._field = _aniso.Field.linear(tuple(map(float, direction)))


METALS = dict(_aniso.Bsdf.metals())
"""``F0`` (linear RGB) of the metal presets, from measured complex indices of refraction."""

def _short(values) -> Tuple[float, ...]:
    """Float32 values as the shortest floats that round to them (0.14, not 0.14000000059604645)."""
    return tuple(float(str(np.float32(v))) for v in values)


METAL_IOR = {name: (_short(eta), _short(k)) for name, eta, k in _aniso.Fresnel.metals()}
"""``(eta, k)`` of the metal presets, each per RGB channel (near 650, 550 and 450 nm): the
measured complex indices of refraction ``eta + i k`` that :meth:`Fresnel.metal` uses."""


def _colour(value, name: str) -> Tuple[float, float, float]:
    """A number (the same for the three channels) or three numbers, as floats."""
    if isinstance(value, str):
        raise TypeError(f"`{name}` must be a number or three numbers, got {value!r}")
    try:
        return (float(value),) * 3
    except TypeError:
        pass
    try:
        colour = tuple(float(c) for c in value)
    except (TypeError, ValueError) as error:
        raise TypeError(f"`{name}` must be a number or three numbers: {error}") from error
    if len(colour) != 3:
        raise TypeError(f"`{name}` must be a number or three numbers, got {len(colour)}")
    return colour


class Fresnel:
    """A conductor's Fresnel reflectance ``F(cos)`` per RGB channel, ``cos = E.h`` (beyond the
    paper). Build with one of:

    - :meth:`conductor`: the exact unpolarized reflectance of the complex index of refraction
      ``eta + i k`` (as Mitsuba's ``fresnel_conductor``);
    - :meth:`metal`: that of a measured metal preset (:data:`METAL_IOR`);
    - :meth:`f82_tint`: Hoffman's F82-tint, ``F0 + (1 - F0) (1 - cos)^5 - a cos (1 - cos)^6``
      with ``a`` such that ``F(1/7) = tint F_Schlick(1/7)`` (as OpenPBR's metal), clamped to
      ``[0, 1]``;
    - :meth:`schlick`: Schlick's ``F0 + (1 - F0) (1 - cos)^5``.

    Colours are a number (all three channels) or three numbers. Bad values raise
    ``ValueError`` naming the parameter (``eta``, ``k``, ``F0``, ``tint``).
    """

    def __init__(self, inner: "_aniso.Fresnel") -> None:
        self._fresnel = inner

    @classmethod
    def conductor(cls, eta, k) -> "Fresnel":
        """The complex index of refraction ``eta + i k`` relative to the outside medium:
        ``eta`` finite and > 0, ``k`` finite and >= 0, per channel."""
        return cls(_aniso.Fresnel.conductor(_colour(eta, "eta"), _colour(k, "k")))

    @classmethod
    def metal(cls, name: str) -> "Fresnel":
        """The measured conductor of a preset (a key of :data:`METAL_IOR`)."""
        return cls(_aniso.Fresnel.metal(str(name)))

    @classmethod
    def f82_tint(cls, f0, tint) -> "Fresnel":
        """F82-tint with reflectance ``f0`` at normal incidence and ``tint`` at ``cos = 1/7``
        (relative to Schlick's curve there), each in ``[0, 1]``."""
        return cls(_aniso.Fresnel.f82_tint(_colour(f0, "F0"), _colour(tint, "tint")))

    @classmethod
    def schlick(cls, f0) -> "Fresnel":
        """Schlick's approximation with ``f0`` in ``[0, 1]``; ``f0 = 1`` gives ``F = 1``."""
        return cls(_aniso.Fresnel.schlick(_colour(f0, "F0")))

    @property
    def kind(self) -> str:
        """``"conductor"``, ``"f82-tint"`` or ``"schlick"``."""
        return self._fresnel.kind

    @property
    def parameters(self) -> Tuple[float, ...]:
        """``eta`` then ``k`` (conductor), ``F0`` then ``tint`` (F82-tint) or ``F0``
        (Schlick), per RGB channel; see :attr:`parameter_names`."""
        return _short(self._fresnel.parameters)

    @property
    def parameter_names(self) -> Tuple[str, ...]:
        """The names of :attr:`parameters`, such as ``"eta.r"``."""
        return tuple(self._fresnel.parameter_names)

    def eval(self, cos) -> np.ndarray:
        """``F`` per RGB channel at each cosine (clamped to ``[0, 1]``), float64 of shape
        ``cos.shape + (3,)``."""
        c = np.asarray(cos, dtype=np.float64)
        flat = np.ascontiguousarray(c.reshape(-1))
        return self._fresnel._eval(flat).reshape(c.shape + (3,))

    def __eq__(self, other) -> bool:
        return isinstance(other, Fresnel) and self._fresnel == other._fresnel

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        kind = self.kind.replace("-", "_")
        p = self.parameters
        if len(p) == 3:
            return f"Fresnel.{kind}({p})"
        return f"Fresnel.{kind}({p[:3]}, {p[3:]})"


class Bsdf:
    """Any model as a physically based conductor BSDF (beyond the paper).

    Takagi: ``f = F(E.h) D(h) G2(L, E) / (4 |n.L| |n.E|)`` with ``D = phi / Z`` (eq. 9
    normalized) and Smith's height-correlated ``G2``. GGX: the same with GGX's ``D`` and
    closed-form ``Lambda``, ``pdf = G1(E) D(h) / (4 |n.E|)`` (visible normals). Ohira:
    ``f = F psi(L) / Z_psi`` about the eye's mirror direction. ``F`` is a :class:`Fresnel`
    term of any kind (RGB). ``f = 0`` and ``pdf = 0`` where ``L`` or ``E`` is below the
    surface; ``pdf`` is exactly the density ``sample`` draws from.
    """

    def __init__(self, inner: "_aniso.Bsdf") -> None:
        self._bsdf = inner

    @classmethod
    def conductor(cls, model: _Model, f0: Union[str, Tuple[float, float, float]]) -> "Bsdf":
        """A conductor with Schlick's Fresnel of ``f0`` (three components in [0, 1]), or, for
        a metal's name (a key of :data:`METALS`), the exact Fresnel reflectance of its measured
        complex index of refraction (:meth:`Fresnel.metal`)."""
        if isinstance(f0, str):
            return cls(_aniso.Bsdf.metal(model._model, f0))
        return cls(_aniso.Bsdf.conductor(model._model, tuple(float(c) for c in f0)))

    @classmethod
    def with_fresnel(
        cls, model: _Model, fresnel: Fresnel, sample_visible: bool = True, energy_compensation: bool = False
    ) -> "Bsdf":
        """A conductor with the Fresnel term ``fresnel`` of any kind. ``sample_visible=False``
        draws Takagi's facet normals with density ``D cos`` (the paper-exact sampler) instead of
        its visible normals, as Mitsuba's ``roughconductor`` names the choice; GGX always
        samples its visible normals and Ohira's lobe has no facets. ``energy_compensation=True``
        adds the lobe that keeps the energy of multiple scattering between facets (Takagi and
        GGX: with ``F = 1`` the albedo is 1; Ohira's lobe is left as it is)."""
        if not isinstance(fresnel, Fresnel):
            raise TypeError(f"`fresnel` must be an aniso.Fresnel, got {type(fresnel).__name__}")
        inner = _aniso.Bsdf.with_fresnel(
            model._model, fresnel._fresnel, bool(sample_visible), bool(energy_compensation)
        )
        return cls(inner)

    @property
    def fresnel(self) -> Fresnel:
        """Its Fresnel term."""
        return Fresnel(self._bsdf.fresnel)

    @property
    def sample_visible(self) -> bool:
        """Whether the facet normals are drawn from the visible normals."""
        return self._bsdf.sample_visible

    @property
    def energy_compensation(self) -> bool:
        """Whether the energy of multiple scattering between facets is compensated."""
        return self._bsdf.energy_compensation

    def eval(self, normal, tangent, light, view) -> np.ndarray:
        """``f(L, E)``, RGB per steradian without the cosine, shape ``(..., 3)``."""
        shape, (n, t, l, v) = _rows(normal, tangent, light, view, names=("normal", "tangent", "light", "view"))
        return self._bsdf._eval((n, t, l, v)).reshape(shape + (3,))

    def pdf(self, normal, tangent, light, view) -> np.ndarray:
        """The solid-angle density of ``light`` under :meth:`sample`, shape ``(...)``."""
        shape, (n, t, l, v) = _rows(normal, tangent, light, view, names=("normal", "tangent", "light", "view"))
        return self._bsdf._pdf((n, t, l, v)).reshape(shape)

    def sample(self, normal, tangent, view, u):
        """Draws light directions for uniform ``u`` of shape ``(..., 2)``: returns
        ``(light (..., 3), pdf (...), weight (..., 3))`` with ``weight = f |n.L| / pdf``; a
        failed sample gives zeros."""
        u = _checked(u, "u", 2)
        lead, (n, t, v) = _rows(normal, tangent, view, names=("normal", "tangent", "view"), extra=(u.shape[:-1],))
        u1 = _scalars(u[..., 0], lead, "u")
        u2 = _scalars(u[..., 1], lead, "u")
        light, pdf, weight = self._bsdf._sample(n, t, v, u1, u2)
        return light.reshape(lead + (3,)), pdf.reshape(lead), weight.reshape(lead + (3,))


FIT_TAKAGI_C: float = _aniso.FIT_TAKAGI_C
"""Takagi's ``c`` in every fitted model (40, the paper's value): the normalized NDF depends only
on ``c/a`` and ``c/b``."""
FIT_OHIRA_R: float = _aniso.FIT_OHIRA_R
"""Ohira's ``r`` in every fitted model (20, ``c/2``): the normalized lobe depends only on ``r/p``
and ``r/q``."""
FIT_VIEWS: Tuple[Tuple[float, float], ...] = tuple(tuple(view) for view in _aniso.FIT_VIEWS)
"""The views a fit's error is averaged over, as (angle from the normal, azimuth from the
scratches) in degrees."""

_MODEL_CLASSES = {"takagi": Takagi, "ohira": Ohira, "ggx": Ggx}


def _wrap(inner: "_aniso.Model") -> _Model:
    """The Python class of a compiled model: :class:`Takagi`, :class:`Ohira` or :class:`Ggx`."""
    model = _MODEL_CLASSES[inner.name].__new__(_MODEL_CLASSES[inner.name])
    model._model = inner
    return model


def _compiled(model, name: str) -> "_aniso.Model":
    if not isinstance(model, _Model):
        raise TypeError(f"`{name}` must be an aniso model (Takagi, Ohira or Ggx), got {type(model).__name__}")
    return model._model


def _name(value, name: str) -> str:
    if not isinstance(value, str):
        raise TypeError(f"`{name}` must be a model name (a str), got {type(value).__name__}")
    return value


@dataclass(frozen=True, eq=False, repr=False)
class Fit:
    """The result of a fit between the models (beyond the paper; :func:`fit`, :func:`openpbr`).

    ``residual`` is the relative L2 difference of the cosine-weighted BSDFs (``F = 1``) of the
    source and :attr:`model`, averaged over the views of :data:`FIT_VIEWS`: 0 for the same
    lobe, about 1 for lobes that do not overlap. ``converged`` says whether the optimizer
    converged (when not, ``model`` is the best point it found), ``evaluations`` how many times
    the error was evaluated, ``at_range_end`` whether a fitted width lies at an end of the range
    a fit explores (slopes ``6.5e-4..1.28``, GGX's ``alpha`` range): the best within the range,
    not the unconstrained minimum.
    """

    model: _Model
    residual: float
    converged: bool
    evaluations: int
    at_range_end: bool

    @classmethod
    def _of(cls, inner: "_aniso.Fit") -> "Fit":
        return cls(_wrap(inner.model), float(inner.residual), bool(inner.converged), int(inner.evaluations),
                   bool(inner.at_range_end))

    def __repr__(self) -> str:
        model = f"{type(self.model).__name__}{_short(self.model.parameters)}"
        return (f"Fit({model}, residual={self.residual:.4g}, converged={self.converged}, "
                f"evaluations={self.evaluations}, at_range_end={self.at_range_end})")


def fit(source: _Model, to: str, start: Optional[_Model] = None) -> Fit:
    """The model of kind ``to`` (``"takagi"``, ``"ohira"``, ``"ggx"`` or an alias such as
    ``"microfacet"``) whose BSDF is closest to ``source``'s: the two widths are fitted by
    Levenberg-Marquardt, from the half-width match or from ``start`` (a model of kind ``to``);
    Takagi's ``c`` is :data:`FIT_TAKAGI_C` and Ohira's ``r`` :data:`FIT_OHIRA_R` by convention.
    Runs with the GIL released (about 10-50 ms).

    Raises ``ValueError`` naming ``to`` for an unknown model and ``start`` for one of another
    kind; ``TypeError`` for a source or start that is not a model.
    """
    to = _name(to, "to")
    inner_start = None if start is None else _compiled(start, "start")
    return Fit._of(_aniso.fit(_compiled(source, "source"), to, inner_start))


def openpbr(model: str, roughness: float, anisotropy: float = 0.0) -> Fit:
    """The model named ``model`` for OpenPBR's ``specular_roughness`` and
    ``specular_roughness_anisotropy`` (each in ``[0, 1]``): GGX by OpenPBR's mapping
    ``alpha_t = r^2 sqrt(2 / (1 + (1 - a)^2))``, ``alpha_b = (1 - a) alpha_t`` (each at least
    0.001), with ``alpha_u = alpha_b`` along the scratches and ``alpha_v = alpha_t`` (residual 0,
    no evaluations); Takagi's and Ohira's models by their :func:`fit` to that GGX.

    Raises ``ValueError`` naming ``roughness`` or ``anisotropy`` when one is NaN or outside
    ``[0, 1]``, and ``model`` for an unknown model.
    """
    return Fit._of(_aniso.openpbr(_name(model, "model"), float(roughness), float(anisotropy)))


def fit_residual(a: _Model, b: _Model) -> float:
    """The residual of ``b`` against ``a``, as :attr:`Fit.residual` (not symmetric: the
    quadrature and the normalization are ``a``'s)."""
    return float(_aniso.fit_residual(_compiled(a, "a"), _compiled(b, "b")))
