"""The README's Python and Mitsuba quick starts (python/examples/quickstart*.py, kept equal
to the README by scripts/check-readme.sh) and docs/python.md's Fresnel and fit examples
(python/examples/fresnel.py, fit.py) run and give what they say."""

import importlib.util
import os
import pathlib
import runpy
import subprocess
import sys

import numpy as np
import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"


def test_python_quickstart(capsys):
    names = runpy.run_path(str(EXAMPLES / "quickstart.py"), run_name="__main__")
    assert "highlight centres:" in capsys.readouterr().out
    assert names["phi"].shape == (720,) and names["phi"].dtype == np.float32
    assert 0 < names["phi"].max() <= 80  # 0 < phi(H) <= 2c
    assert names["rgb"].shape == (720, 3) and np.isfinite(names["rgb"]).all()
    light, pdf, weight = names["L"], names["pdf"], names["weight"]
    assert light.shape == (720, 3) and pdf.shape == (720,) and weight.shape == (720, 3)
    ok = pdf > 0
    assert ok.any()
    np.testing.assert_allclose(np.linalg.norm(light[ok], axis=-1), 1, atol=1e-5)


def test_fresnel_example(capsys):
    names = runpy.run_path(str(EXAMPLES / "fresnel.py"), run_name="__main__")
    assert capsys.readouterr().out.startswith("conductor")
    f = names["gold"].eval(names["cos"])
    assert f.shape == (4, 3) and f.dtype == np.float64 and np.all((f > 0) & (f <= 1))
    assert names["f"].shape == (3,) and np.all(names["f"] > 0)


def test_fit_example(capsys):
    names = runpy.run_path(str(EXAMPLES / "fit.py"), run_name="__main__")
    assert capsys.readouterr().out.startswith("Fit(Takagi(")
    assert names["ggx"].residual == 0 and names["takagi"].converged and names["back"].converged
    assert names["takagi"].model.parameters[2] == 40
    assert 0 < names["takagi"].residual < 1


@pytest.mark.skipif(importlib.util.find_spec("mitsuba") is None, reason="`make python` installs Mitsuba")
def test_mitsuba_quickstart():
    # A process of its own: the snippet sets the variant and registers the plugins itself.
    check = "\nassert isinstance(bsdf, mi.BSDF), bsdf\n"
    code = (EXAMPLES / "quickstart_mitsuba.py").read_text() + check
    env = dict(os.environ)
    env.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, timeout=300)
