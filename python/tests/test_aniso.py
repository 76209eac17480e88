"""The Python package against independent values: the paper's textbook formulas in float64
numpy, the C ABI called through ctypes, and the BSDF's own contract."""

import concurrent.futures
import ctypes
import os

import numpy as np
import pytest

import aniso

RNG = np.random.default_rng(5)


def unit(n):
    v = RNG.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def frame(normal, tangent):
    w = normal / np.linalg.norm(normal, axis=-1, keepdims=True)
    u = tangent - w * np.sum(tangent * w, axis=-1, keepdims=True)
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    return u, np.cross(w, u), w


def chord(x, p, q, r):
    """2 (x_w/r) / ((x_u/p)^2 + (x_v/q)^2 + (x_w/r)^2), 0 where x_w <= 0 (eq. 5, eq. 9)."""
    xu, xv, xw = x
    value = 2 * (xw / r) / ((xu / p) ** 2 + (xv / q) ** 2 + (xw / r) ** 2)
    return np.where(xw > 0, value, 0.0)


def textbook_phi(a, b, c, n, t, l, e):
    u, v, w = frame(n, t)
    h = l / np.linalg.norm(l, axis=-1, keepdims=True) + e / np.linalg.norm(e, axis=-1, keepdims=True)
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    return chord([np.sum(h * u, -1), np.sum(h * v, -1), np.sum(h * w, -1)], a, b, c)


def textbook_rho(p, q, r, n, t, l, e):
    m, _, w = frame(n, t)
    l = l / np.linalg.norm(l, axis=-1, keepdims=True)
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    big_w = 2 * np.sum(w * l, -1, keepdims=True) * w - l
    big_w /= np.linalg.norm(big_w, axis=-1, keepdims=True)
    big_v = np.cross(big_w, m)
    big_v /= np.linalg.norm(big_v, axis=-1, keepdims=True)
    big_u = np.cross(big_v, big_w)
    return chord([np.sum(e * big_u, -1), np.sum(e * big_v, -1), np.sum(e * big_w, -1)], p, q, r)


def ggx_lambda(au, av, x):
    """Smith's Lambda of GGX in closed form for unit ``x = (x_u, x_v, x_w)``, ``x_w > 0``."""
    xu, xv, xw = x
    return (np.sqrt(1 + (au**2 * xu**2 + av**2 * xv**2) / xw**2) - 1) / 2


def textbook_ggx(au, av, n, t, l, e):
    """GGX's ``f`` (with ``F = 1``) and visible-normal ``pdf`` in float64: ``D`` of the
    anisotropic Trowbridge-Reitz distribution, ``G2 = 1 / (1 + Lambda(L) + Lambda(E))``,
    ``f = D G2 / (4 L.w E.w)``, ``pdf = G1(E) D / (4 E.w)``; 0 where ``L`` or ``E`` is below."""
    u, v, w = frame(n, t)
    l = l / np.linalg.norm(l, axis=-1, keepdims=True)
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    h = l + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    local = lambda x: [np.sum(x * u, -1), np.sum(x * v, -1), np.sum(x * w, -1)]  # noqa: E731
    (hu, hv, hw), lw, ew = local(h), local(l)[2], local(e)[2]
    d = 1 / (np.pi * au * av * (hu**2 / au**2 + hv**2 / av**2 + hw**2) ** 2)
    above = (lw > 0) & (ew > 0)
    lw, ew = np.where(above, lw, 1.0), np.where(above, ew, 1.0)
    lam_l = ggx_lambda(au, av, [np.sum(l * u, -1), np.sum(l * v, -1), lw])
    lam_e = ggx_lambda(au, av, [np.sum(e * u, -1), np.sum(e * v, -1), ew])
    f = d / (1 + lam_l + lam_e) / (4 * lw * ew)
    pdf = d / (1 + lam_e) / (4 * ew)
    return np.where(above, f, 0.0), np.where(above, pdf, 0.0)


@pytest.fixture(scope="module")
def points():
    n = unit(4000)
    return n, unit(4000), unit(4000), unit(4000)


def test_models_match_the_textbook_formulas_in_float64(points):
    n, t, l, e = points
    for (a, b, c) in [(1, 4, 40), (0.5, 8, 60), (1, 1, 1)]:
        got = aniso.Microfacet(a, b, c).eval(n, t, l, e)
        want = textbook_phi(a, b, c, n, t, l, e)
        assert got.dtype == np.float32 and got.shape == (4000,)
        assert np.max(np.abs(got - want)) <= 1e-5 * 2 * c * (c / a) / 10
        rho = aniso.Ohira(a, b, c / 2).eval(n, t, l, e)
        assert np.max(np.abs(rho - textbook_rho(a, b, c / 2, n, t, l, e))) <= 1e-5 * c * (c / a) / 10
    assert aniso.Ohira.matched_to(aniso.Microfacet(1, 4, 40)).parameters == (1.0, 4.0, 20.0)


def test_ggx_bsdf_matches_the_textbook_formulas_in_float64(points):
    n, t, l, e = points
    worst = 0.0
    for au, av in [(0.05, 0.3), (0.3, 0.05), (0.2, 0.2), (0.5, 1.0), (0.01, 0.1)]:
        bsdf = aniso.Bsdf.conductor(aniso.Ggx(au, av), (1.0, 1.0, 1.0))
        f, pdf = bsdf.eval(n, t, l, e), bsdf.pdf(n, t, l, e)
        want_f, want_pdf = textbook_ggx(au, av, n, t, l, e)
        assert f.shape == (4000, 3) and pdf.shape == (4000,)
        assert np.array_equal(f[:, 0], f[:, 1]) and np.array_equal(f[:, 0], f[:, 2])
        assert np.all(f[want_f == 0] == 0) and np.all(pdf[want_pdf == 0] == 0)
        for got, want in [(f[:, 0], want_f), (pdf, want_pdf)]:
            # Relative where the value is not tiny next to the lobe's peak; f32 elsewhere.
            big = want > 1e-4 * want.max()
            assert np.count_nonzero(big) > 100
            error = np.abs(got[big] - want[big]) / want[big]
            worst = max(worst, error.max())
            assert np.all(np.abs(got - want) <= 1e-4 * want + 1e-6 * want.max())
    assert worst < 1e-4, worst


def test_ggx_is_a_bsdf_only_and_takagi_is_the_microfacet_model():
    ggx = aniso.Ggx(0.1, 0.3)
    assert ggx.parameters == pytest.approx((0.1, 0.3)) and repr(ggx).startswith("Ggx(")
    with pytest.raises(ValueError, match="no local-shading form"):
        ggx.eval([0, 0, 1], [1, 0, 0], [0, 0.2, 1], [0, 0, 1])
    with pytest.raises(ValueError, match="no local-shading form"):
        aniso.Material.metal((0.9, 0.9, 0.9), ggx)
    with pytest.raises(ValueError, match="no local-shading form"):
        aniso.Material.plastic((0.9, 0.1, 0.1), ggx)
    for f0 in ["gold", (0.9, 0.6, 0.3)]:
        assert aniso.Bsdf.conductor(ggx, f0).eval([0, 0, 1], [1, 0, 0], [0, 0.2, 1], [0, 0, 1]).max() > 0
    assert aniso.Microfacet is aniso.Takagi and {"Takagi", "Microfacet", "Ggx"} <= set(aniso.__all__)
    assert aniso.Takagi(1, 4, 40)._model.name == "takagi" and aniso.Takagi(1, 4, 40)._model.kind == "microfacet"
    assert aniso.Ohira.matched_to(aniso.Takagi(1, 4, 40)).parameters == (1.0, 4.0, 20.0)
    with pytest.raises(TypeError, match="matched_to"):
        aniso.Ohira.matched_to(ggx)


def test_values_equal_the_c_abi_where_the_same_kernel_runs(points):
    library = os.environ.get("ANISO_LIB")
    if not library:
        pytest.skip("ANISO_LIB (the path of libaniso.so) is set by `make python-test`")
    lib = ctypes.CDLL(library)
    n, t, l, e = (np.ascontiguousarray(x, dtype=np.float32) for x in points)
    count = n.shape[0]
    cols = [np.ascontiguousarray(x[:, k]) for x in (n, t, l, e) for k in range(3)]
    pointer = ctypes.POINTER(ctypes.c_float)

    class Soa3(ctypes.Structure):
        _fields_ = [("x", pointer), ("y", pointer), ("z", pointer)]

    class Shading(ctypes.Structure):
        _fields_ = [("normal", Soa3), ("tangent", Soa3), ("light", Soa3), ("view", Soa3)]

    soa = [Soa3(*(c.ctypes.data_as(pointer) for c in cols[3 * i : 3 * i + 3])) for i in range(4)]
    shading = Shading(*soa)
    params = (ctypes.c_float * 3)(1.0, 4.0, 40.0)
    out = np.zeros(count, dtype=np.float32)
    status = lib.aniso_microfacet_eval(params, ctypes.byref(shading), ctypes.c_size_t(count), out.ctypes.data_as(pointer))
    assert status == 0
    assert np.array_equal(out, aniso.Microfacet(1, 4, 40).eval(n, t, l, e))


def test_shapes_broadcasting_and_dtypes():
    m = aniso.Microfacet(1, 4, 40)
    normals = unit(20).reshape(4, 5, 3)
    got = m.eval(normals, [1.0, 0.0, 0.0], np.array([0.3, 1.0, 0.2]), np.array([[0.0, 1.0, 1.0]], dtype=np.float32))
    assert got.shape == (4, 5)
    single = m.eval(normals[1, 2], [1.0, 0.0, 0.0], [0.3, 1.0, 0.2], [0.0, 1.0, 1.0])
    assert single.shape == () and np.isclose(single, got[1, 2])
    assert np.array_equal(m.eval(normals.astype(np.float64), [1, 0, 0], [0.3, 1, 0.2], [0, 1, 1]), got)
    material = aniso.Material.metal((0.9, 0.9, 0.95), m)
    assert material.shade(normals, [1, 0, 0], [0.3, 1, 0.2], [0, 1, 1]).shape == (4, 5, 3)
    with pytest.raises(TypeError, match="float32 or float64"):
        m.eval(np.ones((3, 3), dtype=np.int32), [1, 0, 0], [0, 1, 0], [0, 1, 0])
    with pytest.raises(TypeError, match=r"shape \(\.\.\., 3\)"):
        m.eval(np.ones((3, 2)), [1, 0, 0], [0, 1, 0], [0, 1, 0])
    with pytest.raises(TypeError, match="broadcast"):
        m.eval(np.ones((3, 3)), np.ones((4, 3)), [0, 1, 0], [0, 1, 0])
    with pytest.raises(TypeError):
        m.eval("up", [1, 0, 0], [0, 1, 0], [0, 1, 0])


def test_bad_parameters_are_value_errors_naming_them():
    for make, name in [
        (lambda: aniso.Microfacet(0, 4, 40), "`a`"),
        (lambda: aniso.Microfacet(1, float("nan"), 40), "`b`"),
        (lambda: aniso.Ohira(1, 4, -1), "`r`"),
        (lambda: aniso.Ggx(0, 0.1), "`alpha_u`"),
        (lambda: aniso.Ggx(0.1, float("inf")), "`alpha_v`"),
        (lambda: aniso.Ggx(0.1, 2.5), "`alpha_v`"),
        (lambda: aniso.Ggx(float("nan"), 0.1), "`alpha_u`"),
        (lambda: aniso.Bsdf.conductor(aniso.Ggx(0.1, 0.2), (0, -0.1, 0)), "F0"),
        (lambda: aniso.Spun([0, 0, 0], [0, 0, 0]), "axis"),
        (lambda: aniso.Bsdf.conductor(aniso.Microfacet(1, 4, 40), (1.5, 0, 0)), "F0"),
        (lambda: aniso.Bsdf.conductor(aniso.Microfacet(1, 4, 40), "tin"), "tin"),
        (lambda: aniso.Fresnel.conductor((1.5, float("nan"), 1.0), 2.0), "`eta`"),
        (lambda: aniso.Fresnel.conductor(float("inf"), 2.0), "`eta`"),
        (lambda: aniso.Fresnel.conductor((1.5, 0.0, 1.0), 2.0), "`eta`"),
        (lambda: aniso.Fresnel.conductor(-1.0, 2.0), "`eta`"),
        (lambda: aniso.Fresnel.conductor(1.5, (2.0, 2.0, -0.1)), "`k`"),
        (lambda: aniso.Fresnel.conductor(1.5, float("nan")), "`k`"),
        (lambda: aniso.Fresnel.conductor(1.5, float("-inf")), "`k`"),
        (lambda: aniso.Fresnel.conductor(1.5, 1e39), "`k`"),  # beyond float32
        (lambda: aniso.Fresnel.f82_tint(1.1, 0.5), "`F0`"),
        (lambda: aniso.Fresnel.f82_tint(0.5, (0.5, 0.5, -0.01)), "`tint`"),
        (lambda: aniso.Fresnel.f82_tint(0.5, float("nan")), "`tint`"),
        (lambda: aniso.Fresnel.schlick((0.5, 1.5, 0.5)), "`F0`"),
        (lambda: aniso.Fresnel.metal("tin"), "unknown metal `tin`"),
    ]:
        with pytest.raises(ValueError, match=name):
            make()


def test_awkward_vectors_give_zero_never_nan():
    m = aniso.Microfacet(1, 4, 40)
    awkward = np.array([[0, 0, 0], [np.nan, 1, 0], [np.inf, 0, 0], [0, 1, 0]], dtype=np.float32)
    got = m.eval([0, 1, 0], awkward, [0.3, 1, 0.2], [0, 1, 1])
    assert np.all(np.isfinite(got)) and np.all(got[:3] == 0)


def test_tangent_fields_follow_the_papers_frames():
    theta = np.linspace(0.1, 6.0, 50)
    positions = np.stack([0.5 * np.cos(theta), np.zeros_like(theta), 0.5 * np.sin(theta)], -1)
    got = aniso.Spun([0, 0, 0], [0, 1, 0]).tangents(positions, [0, 1, 0])
    want = np.stack([-np.sin(theta), np.zeros_like(theta), np.cos(theta)], -1)  # eq. 15's u
    assert np.max(np.abs(got - want)) < 1e-5
    assert np.allclose(aniso.Linear([2, 0, 0]).tangents(positions, [0, 1, 0]), [1, 0, 0])
    spiral = aniso.Spiral([0, 0, 0], [0, 1, 0], 0.01).tangents(positions, [0, 1, 0])
    assert np.allclose(np.linalg.norm(spiral, axis=-1), 1, atol=1e-5)


def test_bsdf_sampling_is_consistent_and_conserves_energy():
    for model in [aniso.Microfacet(1, 4, 40), aniso.Ohira(1, 4, 20), aniso.Ggx(0.1, 0.4), aniso.Ggx(0.6, 0.2)]:
        bsdf = aniso.Bsdf.conductor(model, (1.0, 1.0, 1.0))
        view = np.array([np.sin(0.6), 0.0, np.cos(0.6)])
        u = RNG.random((20000, 2))
        light, pdf, weight = bsdf.sample([0, 0, 1], [1, 0, 0], view, u)
        ok = pdf > 0
        assert light.shape == (20000, 3) and np.all(light[~ok] == 0) and np.all(weight[~ok] == 0)
        again = bsdf.pdf([0, 0, 1], [1, 0, 0], light[ok], view)
        assert np.allclose(again, pdf[ok], rtol=1e-5)
        f = bsdf.eval([0, 0, 1], [1, 0, 0], light[ok], view)
        assert np.allclose(weight[ok], f * light[ok, 2:3] / pdf[ok, None], rtol=1e-5)
        w = np.where(ok, weight[:, 0], 0.0)
        assert w.mean() <= 1.0 + 3 * w.std() / np.sqrt(len(w))
        below = bsdf.eval([0, 0, 1], [1, 0, 0], [0.3, 0, -1], view)
        assert np.all(below == 0)
    names = {"aluminium", "steel", "chrome", "gold", "copper", "silver", "titanium", "nickel", "brass"}
    assert set(aniso.METALS) == names and set(aniso.METAL_IOR) == names


def test_takagi_samples_visible_normals_unless_told_not_to():
    model, white = aniso.Microfacet(1, 4, 40), aniso.Fresnel.schlick((1.0, 1.0, 1.0))
    visible, paper = aniso.Bsdf.with_fresnel(model, white), aniso.Bsdf.with_fresnel(model, white, sample_visible=False)
    assert visible.sample_visible and not paper.sample_visible
    view = np.array([np.sin(np.radians(80)), 0.0, np.cos(np.radians(80))])
    u = RNG.random((100000, 2))
    largest = [b.sample([0, 0, 1], [1, 0, 0], view, u)[2][:, 0].max() for b in (visible, paper)]
    # Visible normals bound the weight near G2 / G1 <= 1; D cos sampling reaches about 20 here.
    assert largest[0] <= 1.3 and largest[1] > 5.0, largest
    means = [b.sample([0, 0, 1], [1, 0, 0], view, u)[2][:, 0].mean() for b in (visible, paper)]
    assert abs(means[0] - means[1]) < 0.02, means


def test_many_threads_at_once_give_the_single_threaded_results(points):
    n, t, l, e = points
    m = aniso.Microfacet(1, 4, 40)
    bsdf = aniso.Bsdf.conductor(m, "copper")
    want = m.eval(n, t, l, e), bsdf.eval(n, t, l, e)
    with concurrent.futures.ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda _: (m.eval(n, t, l, e), bsdf.eval(n, t, l, e)), range(32)))
    for got in results:
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


def test_docstrings_cite_the_paper():
    assert "eq. 6-9" in aniso.Microfacet.__doc__ and "eq. 1-5" in aniso.Ohira.__doc__
    assert "eq. 7" in aniso.Material.__doc__


def test_fresnel_kinds_and_their_parameters():
    gold = aniso.Fresnel.metal("gold")
    assert gold.kind == "conductor" and gold.parameters == aniso.METAL_IOR["gold"][0] + aniso.METAL_IOR["gold"][1]
    assert gold.parameter_names == ("eta.r", "eta.g", "eta.b", "k.r", "k.g", "k.b")
    assert gold == aniso.Fresnel.conductor(*aniso.METAL_IOR["gold"]) and gold != aniso.Fresnel.metal("copper")
    assert aniso.Fresnel.conductor(1.5, 2.0).parameters == (1.5,) * 3 + (2.0,) * 3
    assert aniso.Fresnel.f82_tint(0.9, (0.5, 0.6, 0.7)).kind == "f82-tint"
    assert aniso.Fresnel.schlick(0.5).parameters == (0.5, 0.5, 0.5)
    assert aniso.Bsdf.conductor(aniso.Ggx(0.1, 0.2), "gold").fresnel == gold  # a name: the measured conductor
    assert aniso.Bsdf.conductor(aniso.Ggx(0.1, 0.2), (0.9, 0.8, 0.7)).fresnel.kind == "schlick"
    assert aniso.Bsdf.with_fresnel(aniso.Ggx(0.1, 0.2), gold).fresnel == gold
    with pytest.raises(TypeError, match="fresnel"):
        aniso.Bsdf.with_fresnel(aniso.Ggx(0.1, 0.2), (0.9, 0.8, 0.7))
    # F0 of the measured conductor is the METALS preset; F(1) is F0 for every kind.
    for name, f0 in aniso.METALS.items():
        assert np.allclose(aniso.Fresnel.metal(name).eval(1.0), f0, atol=1e-6)
    # Shapes: cos of any shape gives (..., 3) float64; cosines are clamped to [0, 1].
    f = gold.eval(np.linspace(-0.5, 1.5, 12).reshape(3, 4))
    assert f.shape == (3, 4, 3) and f.dtype == np.float64
    assert np.array_equal(f[0, 0], gold.eval(0.0)) and np.array_equal(f[-1, -1], gold.eval(1.0))
    assert gold.eval(0.0).tolist() == [1.0, 1.0, 1.0]


def test_conductor_fresnel_matches_the_complex_textbook_formula():
    """The unpolarized reflectance of ``eta + i k`` with complex numpy arithmetic (Snell's law
    for the complex transmitted cosine, then ``r_s`` and ``r_p``), in float64."""
    rng = np.random.default_rng(8)
    cos = np.concatenate([[1.0, 0.0, 1e-4], rng.random(500)])
    for _ in range(50):
        eta, k = rng.uniform(0.05, 5, 3), np.where(rng.random(3) < 0.2, 0.0, rng.uniform(0, 8, 3))
        eta, k = eta.astype(np.float32).astype(np.float64), k.astype(np.float32).astype(np.float64)
        n = eta + 1j * k
        sin2 = 1 - cos[:, None] ** 2
        cos_t = np.sqrt(1 - sin2 / n**2 + 0j)
        rs = (cos[:, None] - n * cos_t) / (cos[:, None] + n * cos_t)
        rp = (n * cos[:, None] - cos_t) / (n * cos[:, None] + cos_t)
        want = (np.abs(rs) ** 2 + np.abs(rp) ** 2) / 2
        got = aniso.Fresnel.conductor(eta, k).eval(cos)
        assert np.max(np.abs(got - want)) < 1e-9, (eta, k)


def test_f82_tint_closed_form():
    """``F(1) = F0``, ``F(1/7) = tint F_Schlick(1/7)``, ``F(0) = 1``, and between them
    ``F0 + (1 - F0) (1 - cos)^5 - a cos (1 - cos)^6`` with ``a = F_Schlick(1/7) (1 - tint) /
    (1/7 (6/7)^6)``, clamped to ``[0, 1]``."""
    for f0, tint in [((0.9, 0.6, 0.3), (0.5, 0.8, 1.0)), ((1.0, 0.0, 0.05), (0.0, 1.0, 0.0)), ((0.5,) * 3, (1.0,) * 3)]:
        fresnel = aniso.Fresnel.f82_tint(f0, tint)
        f0, tint = np.float32(f0).astype(np.float64), np.float32(tint).astype(np.float64)
        schlick = lambda c: f0 + (1 - f0) * (1 - c) ** 5  # noqa: E731
        assert np.allclose(fresnel.eval(1.0), f0, rtol=0, atol=1e-12)
        assert np.allclose(fresnel.eval(1 / 7), np.clip(tint * schlick(1 / 7), 0, 1), rtol=0, atol=1e-12)
        assert np.allclose(fresnel.eval(0.0), 1.0, rtol=0, atol=1e-12)
        a = schlick(1 / 7) * (1 - tint) / (1 / 7 * (6 / 7) ** 6)
        cos = np.linspace(0, 1, 101)[:, None]
        want = np.clip(schlick(cos) - a * cos * (1 - cos) ** 6, 0, 1)
        assert np.max(np.abs(fresnel.eval(cos[:, 0]) - want)) < 1e-12
    assert np.array_equal(aniso.Fresnel.f82_tint(0.7, 1.0).eval([0.2, 0.6]), aniso.Fresnel.schlick(0.7).eval([0.2, 0.6]))


def test_bsdf_fresnel_is_the_fresnel_term_of_the_half_vector():
    """A BSDF's RGB ratio to the same model with ``F = 1`` is ``F(E.h)`` (in float32 lanes)."""
    model = aniso.Ggx(0.3, 0.5)
    white = aniso.Bsdf.conductor(model, (1.0, 1.0, 1.0))
    view, light = unit(2000), unit(2000)
    light[:, 2], view[:, 2] = np.abs(light[:, 2]) + 0.05, np.abs(view[:, 2]) + 0.05
    h = light / np.linalg.norm(light, axis=1, keepdims=True) + view / np.linalg.norm(view, axis=1, keepdims=True)
    cos = np.sum(h / np.linalg.norm(h, axis=1, keepdims=True) * view / np.linalg.norm(view, axis=1, keepdims=True), -1)
    base = white.eval([0, 0, 1], [1, 0, 0], light, view).astype(np.float64)
    ok = base[:, 0] > 1e-3
    for fresnel in [aniso.Fresnel.metal("gold"), aniso.Fresnel.conductor((1.5, 0.3, 2.0), (0.0, 4.0, 1.0)),
                    aniso.Fresnel.f82_tint((0.95, 0.6, 0.5), (0.8, 0.5, 0.2)), aniso.Fresnel.schlick((0.9, 0.5, 0.1))]:
        f = aniso.Bsdf.with_fresnel(model, fresnel).eval([0, 0, 1], [1, 0, 0], light, view)
        ratio = f[ok] / base[ok]
        assert np.max(np.abs(ratio - fresnel.eval(cos[ok]))) < 2e-5, fresnel


# The fit between the models (aniso.fit): its expectations come from the source model itself
# (a GGX fitted to a GGX), from OpenPBR's published formula, and from the fit's own definition
# (the optimum is independent of the start and no worse than the half-width match).

HALF_WIDTH_PER_ALPHA = np.sqrt(np.sqrt(2) - 1)  # GGX's D falls to half its peak at alpha sqrt(sqrt 2 - 1)


def test_fit_recovers_a_ggx_from_a_far_start():
    source = aniso.Ggx(0.1, 0.3)
    fitted = aniso.fit(source, "ggx", start=aniso.Ggx(0.25, 0.12))
    assert isinstance(fitted.model, aniso.Ggx) and isinstance(fitted, aniso.Fit)
    assert fitted.model.parameters == pytest.approx((0.1, 0.3), rel=5e-3)
    assert fitted.residual < 5e-3 and fitted.converged and not fitted.at_range_end
    assert fitted.evaluations > 0
    assert aniso.fit_residual(source, source) == 0.0


def test_fit_to_takagi_fixes_c_and_does_not_depend_on_the_start():
    source = aniso.Ggx(0.1, 0.3)
    fits = [
        aniso.fit(source, "takagi"),
        aniso.fit(source, "takagi", start=aniso.Takagi(1, 1, 40)),
        aniso.fit(source, "microfacet", start=aniso.Takagi(8, 4, 40)),  # the alias, a start across
    ]
    for fitted in fits:
        assert isinstance(fitted.model, aniso.Takagi)
        assert fitted.model.parameters[2] == 40 == aniso.FIT_TAKAGI_C
        assert fitted.converged and not fitted.at_range_end
        assert fitted.model.parameters[:2] == pytest.approx(fits[0].model.parameters[:2], rel=1e-2)
        assert fitted.residual == pytest.approx(aniso.fit_residual(source, fitted.model), rel=1e-6)
    a, b, _ = fits[0].model.parameters
    assert a < b  # the source's rougher direction stays across the scratches
    # The half-width match, computed here (the half-maximum slope of eq. 9 is a/c, b/c), is
    # where the fit starts: the optimum is no worse, and strictly better since the tails differ.
    match = aniso.Takagi(40 * 0.1 * HALF_WIDTH_PER_ALPHA, 40 * 0.3 * HALF_WIDTH_PER_ALPHA, 40)
    assert fits[0].residual < aniso.fit_residual(source, match)
    ohira = aniso.fit(source, "ohira")
    assert isinstance(ohira.model, aniso.Ohira) and ohira.model.parameters[2] == 20 == aniso.FIT_OHIRA_R
    assert 0 < ohira.residual < 1 and ohira.converged


def test_residual_is_zero_for_the_same_lobe_and_near_one_for_disjoint_ones():
    sharp, wide = aniso.Ggx(0.01, 0.01), aniso.Ggx(1.5, 1.5)
    assert aniso.fit_residual(sharp, sharp) == 0.0
    assert 0.9 < aniso.fit_residual(sharp, wide) < 1.1
    assert 0 < aniso.fit_residual(aniso.Ggx(0.1, 0.3), aniso.Ggx(0.11, 0.3)) < 0.2
    assert len(aniso.FIT_VIEWS) == 13 and all(0 <= theta < 90 for theta, _ in aniso.FIT_VIEWS)


@pytest.mark.parametrize("roughness", [0.0, 0.05, 0.2, 0.5, 0.9, 1.0])
@pytest.mark.parametrize("anisotropy", [0.0, 0.3, 0.8, 1.0])
def test_openpbr_ggx_is_openpbrs_formula(roughness, anisotropy):
    r, a = roughness, anisotropy
    alpha_t = r**2 * np.sqrt(2 / (1 + (1 - a) ** 2))
    alpha_b = (1 - a) * alpha_t
    want = (max(alpha_b, 1e-3), max(alpha_t, 1e-3))  # alpha_u along the scratches, alpha_v across
    fitted = aniso.openpbr("ggx", r, a)
    assert isinstance(fitted.model, aniso.Ggx)
    assert fitted.model.parameters == pytest.approx(want, rel=1e-6)
    assert fitted.residual == 0 and fitted.converged and fitted.evaluations == 0


def test_openpbr_defaults_to_isotropic_and_fits_the_other_models_to_its_ggx():
    assert aniso.openpbr("ggx", 0.4).model.parameters == pytest.approx((0.16, 0.16), rel=1e-6)
    ggx = aniso.openpbr("ggx", 0.5, 0.6).model
    for name, cls in [("takagi", aniso.Takagi), ("ohira", aniso.Ohira)]:
        fitted = aniso.openpbr(name, 0.5, 0.6)
        assert isinstance(fitted.model, cls) and fitted.converged and fitted.evaluations > 0
        direct = aniso.fit(ggx, name)
        assert fitted.model.parameters == direct.model.parameters and fitted.residual == direct.residual


def test_fit_is_frozen_and_says_what_it_found():
    fitted = aniso.openpbr("takagi", 0.3, 0.3)
    with pytest.raises(AttributeError):
        fitted.residual = 0.0  # type: ignore[misc]
    text = repr(fitted)
    assert text.startswith("Fit(Takagi(") and "residual=" in text and "converged=True" in text
    assert f"evaluations={fitted.evaluations}" in text
    assert repr(aniso._aniso.openpbr("ggx", 0.3, 0.0)).startswith("Fit(ggx [")


def test_fit_bad_input_raises_errors_naming_the_parameter():
    source = aniso.Ggx(0.1, 0.3)
    for make, name in [
        (lambda: aniso.openpbr("ggx", 1.5), "`roughness`"),
        (lambda: aniso.openpbr("takagi", -0.1), "`roughness`"),
        (lambda: aniso.openpbr("ggx", float("nan")), "`roughness`"),
        (lambda: aniso.openpbr("ggx", 0.5, float("nan")), "`anisotropy`"),
        (lambda: aniso.openpbr("ohira", 0.5, 1.01), "`anisotropy`"),
        (lambda: aniso.openpbr("phong", 0.5), "`model`: unknown model `phong`"),
        (lambda: aniso.fit(source, "phong"), "`to`: unknown model `phong`"),
        (lambda: aniso.fit(source, "ggx", start=aniso.Takagi(1, 4, 40)), "`start`"),
    ]:
        with pytest.raises(ValueError, match=name):
            make()
    for make, name in [
        (lambda: aniso.fit("ggx", "takagi"), "`source`"),
        (lambda: aniso.fit(source, aniso.Takagi), "`to`"),
        (lambda: aniso.fit(source, "ggx", start=(0.1, 0.3)), "`start`"),
        (lambda: aniso.fit_residual(source, None), "`b`"),
    ]:
        with pytest.raises(TypeError, match=name):
            make()


def test_fits_in_many_threads_give_the_single_threaded_result():
    source = aniso.Ggx(0.08, 0.25)
    want = aniso.fit(source, "takagi")
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda _: aniso.fit(source, "takagi"), range(8)))
    for got in results:
        assert got.model.parameters == want.model.parameters and got.residual == want.residual
