"""Type stubs of aniso (see the package docstring)."""

from typing import Dict, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
_Vectors = Union[npt.ArrayLike, Sequence[float]]
_Colour = Tuple[float, float, float]
METALS: Dict[str, _Colour]

class _Model:
    @property
    def parameters(self) -> Tuple[float, ...]: ...
    def eval(self, normal: _Vectors, tangent: _Vectors, light: _Vectors, view: _Vectors) -> npt.NDArray[np.float32]: ...

class Takagi(_Model):
    def __init__(self, a: float, b: float, c: float) -> None: ...

Microfacet = Takagi

class Ggx(_Model):
    def __init__(self, alpha_u: float, alpha_v: float) -> None: ...

class Ohira(_Model):
    def __init__(self, p: float, q: float, r: float) -> None: ...
    @classmethod
    def matched_to(cls, microfacet: Takagi) -> "Ohira": ...

class Material:
    @classmethod
    def metal(cls, colour: Sequence[float], model: _Model) -> "Material": ...
    @classmethod
    def plastic(cls, colour: Sequence[float], model: _Model) -> "Material": ...
    def shade(self, normal: _Vectors, tangent: _Vectors, light: _Vectors, view: _Vectors) -> npt.NDArray[np.float32]: ...

class _Field:
    def tangents(self, positions: _Vectors, normals: _Vectors) -> npt.NDArray[np.float32]: ...

class Spun(_Field):
    def __init__(self, centre: Sequence[float], axis: Sequence[float]) -> None: ...

class Spiral(_Field):
    def __init__(self, centre: Sequence[float], axis: Sequence[float], pitch: float) -> None: ...

class Linear(_Field):
    def __init__(self, direction: Sequence[float]) -> None: ...

class Bsdf:
    @classmethod
    def conductor(cls, model: _Model, f0: Union[Sequence[float], str]) -> "Bsdf": ...
    def eval(self, normal: _Vectors, tangent: _Vectors, light: _Vectors, view: _Vectors) -> npt.NDArray[np.float32]: ...
    def pdf(self, normal: _Vectors, tangent: _Vectors, light: _Vectors, view: _Vectors) -> npt.NDArray[np.float32]: ...
    def sample(
        self, normal: _Vectors, tangent: _Vectors, view: _Vectors, u: npt.ArrayLike
    ) -> Tuple[npt.NDArray[np.float32], npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
