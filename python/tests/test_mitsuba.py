"""The Mitsuba 3 plugins: Mitsuba's own chi-square test, a white furnace through its
BSDFContext, aniso's conductor Fresnel against Mitsuba's ``fresnel_conductor``, ``aniso_ggx``
against Mitsuba's own ``roughconductor``, the Fresnel parameters, and the example render."""

import os
import pathlib

import numpy as np
import pytest

os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")
mi = pytest.importorskip("mitsuba")  # `make python` installs it
mi.set_variant("llvm_ad_rgb")
import drjit as dr  # noqa: E402

import aniso.mitsuba  # noqa: E402
from mitsuba.chi2 import BSDFAdapter, ChiSquareTest, SphericalDomain  # noqa: E402

aniso.mitsuba.register()

# Mitsuba's stock cell integration (a 4x4 rule per cell) is accurate for broad lobes only.
CASES = [
    ("aniso_takagi", dict(a=10, b=20, c=40)),
    ("aniso_takagi", dict(a=20, b=20, c=40)),
    ("aniso_takagi", dict(a=20, b=30, c=40)),
    ("aniso_ohira", dict(p=10, q=20, r=20)),
    ("aniso_ohira", dict(p=20, q=20, r=20)),
    ("aniso_ohira", dict(p=20, q=30, r=20)),
    ("aniso_ggx", dict(alpha_u=0.4, alpha_v=0.8)),
    ("aniso_ggx", dict(alpha_u=0.8, alpha_v=0.4)),
]


def xml(params):
    return "".join(f'<float name="{k}" value="{v}"/>' for k, v in params.items())


@pytest.mark.parametrize("name,params", CASES)
def test_mitsuba_chi_square(name, params):
    for wi in ([0.0, 0.0, 1.0], [0.6, 0.2, float(np.sqrt(1 - 0.4))]):
        sample_func, pdf_func = BSDFAdapter(name, xml(params), wi=wi)
        test = ChiSquareTest(domain=SphericalDomain(), sample_func=sample_func, pdf_func=pdf_func, sample_dim=3)
        # A family-wise significance of 1% over every case and view (Sidak's correction).
        assert test.run(test_count=2 * len(CASES)), test.messages


def sample_weights(bsdf, theta, n, rng):
    """The red sample weights of ``n`` draws through Mitsuba's BSDF context at the view
    ``theta`` degrees from the normal."""
    t = np.radians(theta)
    si = dr.zeros(mi.SurfaceInteraction3f, n)
    si.wi = mi.Vector3f(float(np.sin(t)), 0.0, float(np.cos(t)))
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    u = rng.random((3, n)).astype(np.float32)
    _, weight = bsdf.sample(mi.BSDFContext(), si, mi.Float(u[0]), mi.Point2f(u[1], u[2]))
    return np.array(weight)[0]


@pytest.mark.parametrize("name,params", CASES[:1] + CASES[3:4] + CASES[6:7])
def test_white_furnace_through_the_bsdf_context(name, params):
    bsdf = mi.load_dict({"type": name, **params, "f0": 1.0})
    n = 200_000
    rng = np.random.default_rng(3)
    for theta in (0.0, 45.0, 80.0):
        w = sample_weights(bsdf, theta, n, rng)
        assert np.all(np.isfinite(w)) and np.all(w >= 0)
        assert w.mean() <= 1.0 + 3.0 * w.std() / np.sqrt(n), (theta, w.mean())


COMPENSATED_CASES = [CASES[2], CASES[6]]


@pytest.mark.parametrize("name,params", COMPENSATED_CASES)
def test_energy_compensation_passes_mitsubas_chi_square_and_keeps_the_energy(name, params):
    """The compensated mixture samples its own pdf (Mitsuba's chi-square), and with ``F = 1``
    its mean sample weight is 1: the energy single scattering loses is back."""
    compensated = xml(params) + '<boolean name="energy_compensation" value="true"/>'
    for wi in ([0.0, 0.0, 1.0], [0.6, 0.2, float(np.sqrt(1 - 0.4))]):
        sample_func, pdf_func = BSDFAdapter(name, compensated, wi=wi)
        test = ChiSquareTest(domain=SphericalDomain(), sample_func=sample_func, pdf_func=pdf_func, sample_dim=3)
        assert test.run(test_count=2 * len(COMPENSATED_CASES)), test.messages
    n = 200_000
    rng = np.random.default_rng(5)
    for compensation, theta in [(True, 0.0), (True, 70.0), (False, 0.0)]:
        bsdf = mi.load_dict({"type": name, **params, "f0": 1.0, "energy_compensation": compensation})
        w = sample_weights(bsdf, theta, n, rng)
        bound = 3.0 * w.std() / np.sqrt(n) + 2e-3
        if compensation:
            assert abs(w.mean() - 1.0) <= bound, (name, theta, w.mean())
        else:
            assert w.mean() < 0.97, (name, w.mean())


GGX_ALPHAS = [(0.05, 0.3), (0.3, 0.05), (0.2, 0.2), (0.5, 0.9), (0.02, 0.1)]


def smith_g1(au, av, w):
    """GGX's ``G1 = 1 / (1 + Lambda)`` with the closed-form ``Lambda`` (float64), for local
    ``w`` of shape ``(n, 3)`` above the surface."""
    lam = (np.sqrt(1 + (au**2 * w[:, 0] ** 2 + av**2 * w[:, 1] ** 2) / w[:, 2] ** 2) - 1) / 2
    return 1 / (1 + lam)


def reference_directions(au, av, n, rng):
    """Local ``(wi, wo)`` pairs above the surface: half uniform on the hemisphere, half about
    the mirror direction through a half vector drawn with the lobe's widths."""
    def upper(v):
        v = v / np.linalg.norm(v, axis=1, keepdims=True)
        v[:, 2] = np.abs(v[:, 2])
        return v

    wi = upper(rng.normal(size=(n, 3)))
    wo = upper(rng.normal(size=(n, 3)))
    m = n // 2
    h = np.stack([au * rng.normal(size=m), av * rng.normal(size=m), np.ones(m)], -1)
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    wo[:m] = 2 * np.sum(wi[:m] * h, -1, keepdims=True) * h - wi[:m]
    keep = (wi[:, 2] > 0.02) & (wo[:, 2] > 0.02)
    return wi[keep], wo[keep]


def mitsuba_eval_pdf(bsdf, wi, wo):
    """Mitsuba's ``eval`` (RGB, shape ``(n, 3)``) and ``pdf`` (``(n,)``) in float64."""
    si = dr.zeros(mi.SurfaceInteraction3f, len(wi))
    si.wi = mi.Vector3f(wi.T.astype(np.float32))
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    ctx, wo = mi.BSDFContext(), mi.Vector3f(wo.T.astype(np.float32))
    value, pdf = np.array(bsdf.eval(ctx, si, wo)).T, np.array(bsdf.pdf(ctx, si, wo))
    return value.astype(np.float64), pdf.astype(np.float64)


def relative_error(got, want):
    """The worst relative error where the reference is not tiny (above 1e-4 of its largest),
    after checking that the small values agree to that level."""
    big = want > 1e-4 * want.max()
    assert np.count_nonzero(big) > 100
    assert np.all(np.abs(got - want)[~big] <= 2e-8 * want.max())
    return np.max(np.abs(got[big] - want[big]) / want[big])


def mitsuba_fresnel_conductor(cos, eta, k):
    """Mitsuba's own ``fresnel_conductor(cos_theta_i, eta + i k)`` (float32) per element."""
    f = mi.fresnel_conductor(mi.Float(cos.astype(np.float32)), mi.Complex2f(mi.Float(eta), mi.Float(k)))
    return np.array(f, dtype=np.float64)


def test_conductor_fresnel_matches_mitsubas_fresnel_conductor():
    """``aniso.Fresnel.conductor(eta, k)`` (float64 from float32 parameters) against Mitsuba's
    float32 ``fresnel_conductor`` at random cosines (with normal and near-grazing incidence) and
    random indices (``eta`` in [0.05, 5], ``k`` in [0, 8], a fifth with ``k = 0``), and at every
    metal preset: within 1e-5.

    With ``k = 0`` and ``eta < 1`` (a dielectric seen from the denser side) ``F`` has a
    square-root singularity at the critical cosine ``sqrt(1 - eta^2)``, where float32 cannot
    resolve it (Mitsuba is 4e-5 off at 8e-5 from it); cosines within 1e-3 of it are left out
    here (test_aniso.py compares aniso with the float64 complex formula everywhere)."""
    rng = np.random.default_rng(4)
    cos = np.concatenate([[1.0, 1e-3, 1e-2], rng.random(197)]).astype(np.float32)

    def compare(fresnel, eta, k):
        got = fresnel.eval(cos.astype(np.float64))
        worst = 0.0
        for channel, (e, kk) in enumerate(zip(np.float32(eta), np.float32(k))):
            want = mitsuba_fresnel_conductor(cos, np.full(len(cos), e), np.full(len(cos), kk))
            keep = ~((kk == 0) & (e < 1) & (np.abs(cos - np.sqrt(max(1 - e.astype(np.float64) ** 2, 0.0))) < 1e-3))
            worst = max(worst, np.max(np.abs(got[keep, channel] - want[keep])))
        return worst

    worst = 0.0
    for _ in range(100):
        eta = rng.uniform(0.05, 5, 3).astype(np.float32)
        k = np.where(rng.random(3) < 0.2, 0.0, rng.uniform(0, 8, 3)).astype(np.float32)
        worst = max(worst, compare(aniso.Fresnel.conductor(eta, k), eta, k))
    for name, (eta, k) in aniso.METAL_IOR.items():
        worst = max(worst, compare(aniso.Fresnel.metal(name), eta, k))
    print(f"fresnel_conductor: worst absolute error {worst:.2e}")
    assert worst < 1e-5


def rgb(value):
    return {"type": "rgb", "value": list(value)}


GOLD = aniso.METAL_IOR["gold"]
# (id, roughconductor's Fresnel parameters, aniso_ggx's, the same as an aniso.Fresnel, specular_reflectance)
FRESNEL_CASES = [
    ("none", {"material": "none"}, {"material": "none"}, aniso.Fresnel.schlick(1.0), (1.0, 1.0, 1.0)),
    ("eta-k", {"eta": rgb((0.2, 0.9, 1.5)), "k": rgb((3.5, 2.5, 0.0)), "specular_reflectance": rgb((0.9, 0.7, 0.5))},
     {"eta": rgb((0.2, 0.9, 1.5)), "k": "3.5 2.5 0", "specular_reflectance": rgb((0.9, 0.7, 0.5))},
     aniso.Fresnel.conductor((0.2, 0.9, 1.5), (3.5, 2.5, 0.0)), (0.9, 0.7, 0.5)),
    ("Au", {"eta": rgb(GOLD[0]), "k": rgb(GOLD[1])}, {"material": "Au"}, aniso.Fresnel.metal("gold"), (1.0, 1.0, 1.0)),
]


@pytest.mark.parametrize("reference_fresnel,our_fresnel,fresnel,reflectance", [case[1:] for case in FRESNEL_CASES],
                         ids=[case[0] for case in FRESNEL_CASES])
def test_ggx_matches_mitsubas_roughconductor(reference_fresnel, our_fresnel, fresnel, reflectance):
    """``aniso_ggx`` and ``aniso.Bsdf`` of ``aniso.Ggx`` against Mitsuba 3.9.1's
    ``roughconductor`` with ``distribution: 'ggx'``, ``sample_visible: True`` and the same
    ``alpha_u`` (along the shading frame's ``s``) and ``alpha_v``, at a few hundred direction
    pairs for each alpha pair, with three Fresnel terms: ``material: 'none'`` (``F = 1``) on
    both; the same RGB ``eta`` and ``k`` with a ``specular_reflectance`` on both; Mitsuba's
    ``eta`` and ``k`` set to aniso's gold against ``material: 'Au'``.

    Both plugins' ``eval`` is ``f |cos theta_o|`` (Mitsuba's convention, checked here against
    ``F(wi.h) D G1(wi) G1(wo) / (4 cos theta_i)`` with aniso's float64 ``F``). The models differ
    only in ``G``: Mitsuba's is the separable ``G1(wi) G1(wo)``, aniso's the height-correlated
    ``G2 = 1 / (1 + Lambda(wi) + Lambda(wo))``, so the comparison is
    ``eval_aniso = eval_mitsuba G2 / (G1(wi) G1(wo))`` with ``G1`` and ``G2`` from the
    closed-form ``Lambda`` in float64. ``pdf`` is the visible-normal density
    ``G1(wi) D(h) / (4 cos theta_i)`` in both and is compared directly. ``aniso.Bsdf`` takes
    the directions in random world frames whose tangent is Mitsuba's ``s``, and its ``eval``
    (no cosine, no ``specular_reflectance``) is compared as ``eval_mitsuba / cos theta_o``
    converted as above. Relative error within 1e-4 where the reference is above 1e-4 of its
    largest, per RGB channel.
    """
    rng = np.random.default_rng(11)
    reflectance = np.array(reflectance)
    worst = {}
    for au, av in GGX_ALPHAS:
        wi, wo = reference_directions(au, av, 600, rng)
        reference = mi.load_dict(
            {"type": "roughconductor", "distribution": "ggx", "alpha_u": au, "alpha_v": av, "sample_visible": True,
             **reference_fresnel}
        )
        ours = mi.load_dict({"type": "aniso_ggx", "alpha_u": au, "alpha_v": av, **our_fresnel})
        want, want_pdf = mitsuba_eval_pdf(reference, wi, wo)
        got, got_pdf = mitsuba_eval_pdf(ours, wi, wo)

        # Mitsuba's convention: eval = F D G1 G1 / (4 cos theta_i), i.e. f cos theta_o.
        h = (wi + wo) / np.linalg.norm(wi + wo, axis=1, keepdims=True)
        d = 1 / (np.pi * au * av * (h[:, 0] ** 2 / au**2 + h[:, 1] ** 2 / av**2 + h[:, 2] ** 2) ** 2)
        g1_i, g1_o = smith_g1(au, av, wi), smith_g1(au, av, wo)
        f = fresnel.eval(np.sum(wi * h, -1)) * reflectance
        assert relative_error(want, f * (d * g1_i * g1_o / (4 * wi[:, 2]))[:, None]) < 1e-4

        g2 = 1 / (1 / g1_i + 1 / g1_o - 1)  # 1 / (1 + Lambda_i + Lambda_o)
        converted = want * (g2 / (g1_i * g1_o))[:, None]
        worst[(au, av, "plugin eval")] = relative_error(got, converted)
        worst[(au, av, "plugin pdf")] = relative_error(got_pdf, want_pdf)

        # The Python BSDF in world frames: normal n, tangent t (Mitsuba's s), bitangent n x t.
        n = rng.normal(size=(len(wi), 3))
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        t = np.cross(n, rng.normal(size=(len(wi), 3)))
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        b = np.cross(n, t)
        world = lambda w: w[:, :1] * t + w[:, 1:2] * b + w[:, 2:] * n  # noqa: E731
        bsdf = aniso.Bsdf.with_fresnel(aniso.Ggx(au, av), fresnel)
        f = bsdf.eval(n, t, world(wo), world(wi)).astype(np.float64) * reflectance
        pdf = bsdf.pdf(n, t, world(wo), world(wi)).astype(np.float64)
        worst[(au, av, "Bsdf eval")] = relative_error(f, converted / wo[:, 2:])
        worst[(au, av, "Bsdf pdf")] = relative_error(pdf, want_pdf)
    for key, value in worst.items():
        print(key, f"{value:.2e}")
    assert max(worst.values()) < 1e-4, worst


def test_ggx_plugin_parameters():
    """``alpha`` sets both roughnesses, as for ``roughconductor``; unset ones take the
    registry's defaults ``(0.05, 0.3)``; bad ones are errors naming them."""
    wi, wo = reference_directions(0.2, 0.2, 300, np.random.default_rng(2))
    same = lambda a, b: all(map(np.array_equal, mitsuba_eval_pdf(a, wi, wo), mitsuba_eval_pdf(b, wi, wo)))  # noqa: E731
    assert same(mi.load_dict({"type": "aniso_ggx", "alpha": 0.2}),
                mi.load_dict({"type": "aniso_ggx", "alpha_u": 0.2, "alpha_v": 0.2}))
    default = mi.load_dict({"type": "aniso_ggx"})
    assert same(default, mi.load_dict({"type": "aniso_ggx", "alpha_u": 0.05, "alpha_v": 0.3}))
    assert not same(mi.load_dict({"type": "aniso_ggx", "alpha_u": 0.1}), default)
    with pytest.raises(Exception, match="alpha_v"):
        mi.load_dict({"type": "aniso_ggx", "alpha_v": 0.0})


def test_fresnel_plugin_parameters():
    """``material`` takes the presets and Mitsuba's chemical names of them; ``eta`` and ``k``
    take a float, ``"r g b"``, an rgb value or a uniform spectrum; ``metal`` and ``f0`` still
    work; ``specular_reflectance`` scales ``eval`` and the sample weight; bad values are
    errors naming the parameter."""
    wi, wo = reference_directions(0.2, 0.3, 300, np.random.default_rng(6))
    load = lambda **p: mi.load_dict({"type": "aniso_ggx", "alpha_u": 0.2, "alpha_v": 0.3, **p})  # noqa: E731
    values = lambda bsdf: mitsuba_eval_pdf(bsdf, wi, wo)  # noqa: E731
    same = lambda a, b: all(map(np.array_equal, values(a), values(b)))  # noqa: E731
    for chemical, name in [("Al", "aluminium"), ("Ag", "silver"), ("Au", "gold"), ("Cu", "copper"), ("Cr", "chrome"),
                           ("Fe", "steel"), ("Ti", "titanium"), ("Ni", "nickel"), ("CuZn", "brass")]:
        measured = load(material=name)
        assert same(load(material=chemical), measured) and same(load(metal=name), measured)
        eta, k = aniso.METAL_IOR[name]
        assert same(load(eta=rgb(eta), k=rgb(k)), measured)
    assert not same(load(material="Au"), load(material="Cu"))
    assert same(load(material="none"), load()) and same(load(), load(f0=1.0))
    value, _ = values(load(material="none"))
    assert np.all(value > 0)
    conductor = load(eta=rgb((1.5, 1.5, 1.5)), k=rgb((2.0, 2.0, 2.0)))
    for eta, k in [(1.5, 2.0), ("1.5", "2 2 2"), (mi.ScalarColor3f(1.5), {"type": "spectrum", "value": 2.0})]:
        assert same(load(eta=eta, k=k), conductor)
    assert same(load(eta=1.5), load(eta=1.5, k=1.0))  # k defaults to 1, as in roughconductor
    assert same(load(f0="0.9 0.8 0.7"), load(f0=rgb((0.9, 0.8, 0.7))))

    # specular_reflectance multiplies eval and the sample weight, not the pdf.
    plain, scaled = load(material="Cu"), load(material="Cu", specular_reflectance=rgb((0.5, 0.25, 1.0)))
    (v1, p1), (v2, p2) = values(plain), values(scaled)
    assert np.array_equal(p1, p2) and np.allclose(v2, v1 * [0.5, 0.25, 1.0], rtol=1e-6, atol=0)
    assert same(load(specular_reflectance=0.5), load(specular_reflectance="0.5 0.5 0.5"))
    count = 5000
    si = dr.zeros(mi.SurfaceInteraction3f, count)
    si.wi = mi.Vector3f(0.3, 0.1, float(np.sqrt(0.9)))
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    u = np.random.default_rng(9).random((3, count)).astype(np.float32)
    bs, weight = scaled.sample(mi.BSDFContext(), si, mi.Float(u[0]), mi.Point2f(u[1], u[2]))
    value, pdf = scaled.eval_pdf(mi.BSDFContext(), si, bs.wo)
    weight, value, pdf = np.array(weight).T, np.array(value).T, np.array(pdf)
    ok = np.array(bs.pdf) > 0
    assert np.count_nonzero(ok) > count // 2
    assert np.allclose(weight[ok], value[ok] / pdf[ok, None], rtol=1e-4)

    for params, name in [
        (dict(eta=float("nan"), k=1.0), "`eta`"),
        (dict(eta=0.0, k=1.0), "`eta`"),
        (dict(eta=rgb((1.5, 1.0, float("inf"))), k=1.0), "`eta`"),
        (dict(eta=1.5, k=-1.0), "`k`"),
        (dict(eta=1.5, k="1 nan 1"), "`k`"),
        (dict(k=2.0), "`k` needs `eta`"),
        (dict(eta="1 2"), "`eta`"),
        (dict(material="tin"), "`material`: unknown material `tin`"),
        (dict(metal="tin"), "`metal`: unknown material `tin`"),
        (dict(material="Au", eta=1.5, k=1.0), "only one of"),
        (dict(metal="gold", f0=0.5), "only one of"),
        (dict(f0=1.5), "`F0`"),
        (dict(specular_reflectance=-0.1), "`specular_reflectance`"),
        (dict(specular_reflectance={"type": "bitmap", "data": mi.TensorXf(np.ones((2, 2, 3), dtype=np.float32))}),
         "`specular_reflectance`"),
    ]:
        with pytest.raises(Exception, match=name):
            load(**params)


def test_the_example_renders_a_brushed_cylinder(tmp_path):
    import importlib.util

    path = pathlib.Path(__file__).parents[1] / "examples" / "mitsuba_cylinder.py"
    spec = importlib.util.spec_from_file_location("mitsuba_cylinder", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    image = np.array(example.render(str(tmp_path / "cylinder.png"), size=64, spp=8))
    assert (tmp_path / "cylinder.png").stat().st_size > 0
    luminance = image[..., :3].mean(-1)
    centre = luminance[16:48, 16:48]
    # The object covers the middle of the frame and shows a highlight well above its body.
    assert np.all(np.isfinite(luminance)) and centre.mean() > 0.02
    assert np.percentile(centre, 99) > 3 * np.median(centre)
