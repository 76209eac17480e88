//! The compiled part of the `aniso` Python package: the core crate's batch functions over
//! numpy arrays of shape `(n, 3)` (`float32`, C-contiguous; the Python layer broadcasts and
//! converts). Each call copies its inputs once into structure-of-arrays columns, then runs
//! the batch with the GIL released. The fit between the models (`aniso::fit`) is here too.

use aniso::bsdf::{SampleBatch, SampleOut};
use aniso::glam::Vec3;
use aniso::{BsdfOptions, FacetSampling, Scattering, ShadingBuf, Soa3Buf};
use numpy::ndarray::ArrayView2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

fn value_error(error: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(error.to_string())
}

/// The rows of an `(n, 3)` array as owned columns.
fn columns(array: ArrayView2<'_, f32>, name: &str) -> PyResult<Soa3Buf> {
    if array.ncols() != 3 {
        return Err(PyTypeError::new_err(format!("`{name}` must have shape (..., 3), got {:?}", array.shape())));
    }
    Ok(array.rows().into_iter().map(|row| Vec3::new(row[0], row[1], row[2])).collect())
}

fn shading(
    normal: &PyReadonlyArray2<'_, f32>,
    tangent: &PyReadonlyArray2<'_, f32>,
    light: &PyReadonlyArray2<'_, f32>,
    view: &PyReadonlyArray2<'_, f32>,
) -> PyResult<ShadingBuf> {
    let buf = ShadingBuf {
        normal: columns(normal.as_array(), "normal")?,
        tangent: columns(tangent.as_array(), "tangent")?,
        light: columns(light.as_array(), "light")?,
        view: columns(view.as_array(), "view")?,
    };
    let n = buf.normal.len();
    if [buf.tangent.len(), buf.light.len(), buf.view.len()].iter().any(|&m| m != n) {
        return Err(PyValueError::new_err("normal, tangent, light and view must have the same length"));
    }
    Ok(buf)
}

/// The four shading arrays (normal, tangent, light, view) as one batch, `run` over it with the GIL released.
fn with_batch<'py, T: Send>(
    py: Python<'py>,
    [normal, tangent, light, view]: [PyReadonlyArray2<'py, f32>; 4],
    run: impl FnOnce(&aniso::ShadingBatch<'_>) -> Result<T, aniso::BatchError> + Send,
) -> PyResult<T> {
    let buf = shading(&normal, &tangent, &light, &view)?;
    py.detach(move || run(&buf.batch())).map_err(value_error)
}

/// Interleaves columns back into an `(n, 3)` array.
fn rows<'py>(py: Python<'py>, columns: &Soa3Buf) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let flat: Vec<f32> = (0..columns.len()).flat_map(|i| columns.get(i).to_array()).collect();
    Ok(numpy::ndarray::Array2::from_shape_vec((columns.len(), 3), flat).map_err(value_error)?.into_pyarray(py))
}

/// A specular model of any registered kind, as the Python classes hold it.
#[pyclass(module = "aniso._aniso", frozen, subclass)]
#[derive(Clone)]
pub struct Model {
    inner: aniso::Specular,
}

#[pymethods]
impl Model {
    /// The microfacet model of eq. 6-9 with semi-axes `a` (along the scratches), `b`, `c`.
    #[staticmethod]
    fn microfacet(a: f32, b: f32, c: f32) -> PyResult<Self> {
        Ok(Self { inner: aniso::Specular::Takagi(aniso::Microfacet::new(a, b, c).map_err(value_error)?) })
    }

    /// Anisotropic GGX with roughness `alpha_u` (along the scratches) and `alpha_v` (across);
    /// a BSDF only (no local-shading form).
    #[staticmethod]
    fn ggx(alpha_u: f32, alpha_v: f32) -> PyResult<Self> {
        Ok(Self { inner: aniso::Specular::Ggx(aniso::Ggx::new(alpha_u, alpha_v).map_err(value_error)?) })
    }

    /// Ohira's model of eq. 1-5 with semi-axes `p`, `q`, `r`.
    #[staticmethod]
    fn ohira(p: f32, q: f32, r: f32) -> PyResult<Self> {
        Ok(Self { inner: aniso::Specular::Ohira(aniso::Ohira::new(p, q, r).map_err(value_error)?) })
    }

    /// Ohira's lobe with the microfacet model's angular widths: `(p, q, r) = (a, b, c/2)`.
    #[staticmethod]
    fn ohira_matched_to(microfacet: &Model) -> PyResult<Self> {
        match microfacet.inner {
            aniso::Specular::Takagi(m) => {
                Ok(Self { inner: aniso::Specular::Ohira(aniso::Ohira::matched_to(&m).map_err(value_error)?) })
            }
            _ => Err(PyTypeError::new_err("matched_to takes a Takagi (Microfacet) model")),
        }
    }

    /// The model's label: `"microfacet"`, `"ohira"` or `"ggx"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().label()
    }

    /// The model's registry name: `"takagi"`, `"ohira"` or `"ggx"`.
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.kind().name()
    }

    /// The parameters in the registry's order: `(a, b, c)`, `(p, q, r)` or `(alpha_u, alpha_v)`.
    #[getter]
    fn parameters(&self) -> Vec<f32> {
        self.inner.parameters().to_vec()
    }

    /// The specular factor (eq. 9 or eq. 5) of `n` points; an error for a model without the
    /// local-shading form (GGX), which has a BSDF only.
    fn _eval<'py>(
        &self,
        py: Python<'py>,
        points: [PyReadonlyArray2<'py, f32>; 4],
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let model = self.inner;
        if !model.kind().has_local_shading() {
            return Err(value_error(aniso::ParamError::NoLocalShading { model: model.kind().name() }));
        }
        let out = with_batch(py, points, |batch| {
            let mut out = vec![0.0f32; batch.normal.x.len()];
            model.eval_batch(batch, &mut out).map(|()| out)
        })?;
        Ok(out.into_pyarray(py))
    }
}

/// The colour equation, eq. 7.
#[pyclass(module = "aniso._aniso", frozen, subclass)]
pub struct Material {
    inner: aniso::Material,
}

fn vec3(value: (f32, f32, f32)) -> Vec3 {
    Vec3::new(value.0, value.1, value.2)
}

#[pymethods]
impl Material {
    /// The paper's metal: no diffuse colour, `C_s = colour`.
    #[staticmethod]
    fn metal(colour: (f32, f32, f32), model: &Model) -> PyResult<Self> {
        Ok(Self { inner: aniso::Material::metal(vec3(colour), model.inner).map_err(value_error)? })
    }

    /// The paper's plastic: `C_d = colour`, `C_s` white.
    #[staticmethod]
    fn plastic(colour: (f32, f32, f32), model: &Model) -> PyResult<Self> {
        Ok(Self { inner: aniso::Material::plastic(vec3(colour), model.inner).map_err(value_error)? })
    }

    /// Eq. 7 of `n` points into linear RGB, shape `(n, 3)`.
    fn _shade<'py>(
        &self,
        py: Python<'py>,
        points: [PyReadonlyArray2<'py, f32>; 4],
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let material = self.inner;
        let rgb = with_batch(py, points, |batch| {
            let mut rgb = Soa3Buf::zeros(batch.normal.x.len());
            material.shade_batch(batch, rgb.as_soa_mut()).map(|()| rgb)
        })?;
        rows(py, &rgb)
    }
}

/// A brush tangent field.
#[pyclass(module = "aniso._aniso", frozen, subclass)]
pub struct Field {
    inner: aniso::Brush,
}

#[pymethods]
impl Field {
    /// Scratches in circles about the line through `centre` along `axis`.
    #[staticmethod]
    fn spun(centre: (f32, f32, f32), axis: (f32, f32, f32)) -> PyResult<Self> {
        Ok(Self { inner: aniso::Brush::Spun(aniso::Spun::new(vec3(centre), vec3(axis)).map_err(value_error)?) })
    }

    /// Record grooves: an Archimedean spiral gaining `pitch` radius per turn.
    #[staticmethod]
    fn spiral(centre: (f32, f32, f32), axis: (f32, f32, f32), pitch: f32) -> PyResult<Self> {
        let spiral = aniso::Spiral::new(vec3(centre), vec3(axis), pitch).map_err(value_error)?;
        Ok(Self { inner: aniso::Brush::Spiral(spiral) })
    }

    /// Straight scratches along `direction`.
    #[staticmethod]
    fn linear(direction: (f32, f32, f32)) -> PyResult<Self> {
        Ok(Self { inner: aniso::Brush::Linear(aniso::Linear::new(vec3(direction)).map_err(value_error)?) })
    }

    /// The field's unit tangents in the tangent plane of each point, shape `(n, 3)`.
    fn _tangents<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f32>,
        normals: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (p, n) = (columns(positions.as_array(), "positions")?, columns(normals.as_array(), "normals")?);
        if p.len() != n.len() {
            return Err(PyValueError::new_err("positions and normals must have the same length"));
        }
        let field = self.inner;
        let out = py.detach(move || {
            let mut out = Soa3Buf::zeros(p.len());
            aniso::tangents_batch(&field, p.as_soa(), n.as_soa(), out.as_soa_mut()).map(|()| {
                // Unit tangents in the tangent plane, as the C ABI gives them.
                let unit: Soa3Buf = (0..out.len())
                    .map(|i| aniso::Frame::new(n.get(i), out.get(i)).map_or(Vec3::ZERO, |frame| frame.u))
                    .collect();
                unit
            })
        });
        rows(py, &out.map_err(value_error)?)
    }
}

/// The metal preset named `name`, or a `ValueError` listing the presets.
fn metal(name: &str) -> PyResult<aniso::Metal> {
    aniso::Metal::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = aniso::Metal::ALL.iter().map(|m| m.name()).collect();
        PyValueError::new_err(format!("unknown metal `{name}` (expected one of {})", names.join(", ")))
    })
}

/// A conductor's Fresnel term of any kind: Schlick's, the exact complex index of refraction,
/// or F82-tint.
#[pyclass(module = "aniso._aniso", frozen, eq, subclass)]
#[derive(Clone, PartialEq)]
pub struct Fresnel {
    inner: aniso::Fresnel,
}

#[pymethods]
impl Fresnel {
    /// Schlick's approximation of `f0` (each component in [0, 1]).
    #[staticmethod]
    fn schlick(f0: (f32, f32, f32)) -> PyResult<Self> {
        Ok(Self { inner: aniso::bsdf::Schlick::new(vec3(f0)).map_err(value_error)?.into() })
    }

    /// The exact reflectance of the complex index of refraction `eta + i k` per channel
    /// (`eta` finite and > 0, `k` finite and >= 0).
    #[staticmethod]
    fn conductor(eta: (f32, f32, f32), k: (f32, f32, f32)) -> PyResult<Self> {
        Ok(Self { inner: aniso::bsdf::ComplexIor::new(vec3(eta), vec3(k)).map_err(value_error)?.into() })
    }

    /// Hoffman's F82-tint of `f0` and `tint` (each component in [0, 1]).
    #[staticmethod]
    fn f82_tint(f0: (f32, f32, f32), tint: (f32, f32, f32)) -> PyResult<Self> {
        Ok(Self { inner: aniso::bsdf::F82Tint::new(vec3(f0), vec3(tint)).map_err(value_error)?.into() })
    }

    /// The measured conductor of a metal preset, by name.
    #[staticmethod]
    fn metal(name: &str) -> PyResult<Self> {
        Ok(Self { inner: metal(name)?.conductor().into() })
    }

    /// The term of the kind named `kind` from its parameters, in `parameter_names` order.
    #[staticmethod]
    fn with_parameters(kind: &str, parameters: Vec<f32>) -> PyResult<Self> {
        let kind = aniso::bsdf::FresnelKind::from_name(kind).ok_or_else(|| {
            let names: Vec<&str> = aniso::bsdf::FresnelKind::ALL.iter().map(|k| k.name()).collect();
            PyValueError::new_err(format!("unknown Fresnel kind `{kind}` (expected one of {})", names.join(", ")))
        })?;
        Ok(Self { inner: aniso::Fresnel::with_parameters(kind, &parameters).map_err(value_error)? })
    }

    /// `(name, eta, k)` of each metal preset, `eta` and `k` per RGB channel.
    #[staticmethod]
    #[allow(clippy::type_complexity)]
    fn metals() -> Vec<(&'static str, (f32, f32, f32), (f32, f32, f32))> {
        aniso::Metal::ALL
            .iter()
            .map(|m| {
                let ior = m.conductor();
                (m.name(), ior.eta().into(), ior.k().into())
            })
            .collect()
    }

    /// The kind: `"schlick"`, `"conductor"` or `"f82-tint"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().name()
    }

    /// The parameters, in `parameter_names` order.
    #[getter]
    fn parameters(&self) -> Vec<f32> {
        self.inner.parameters()
    }

    /// The parameters' names, one per RGB channel.
    #[getter]
    fn parameter_names(&self) -> Vec<&'static str> {
        self.inner.kind().parameter_names().to_vec()
    }

    /// `F(cos)` per RGB channel in float64 for `n` cosines (each clamped to [0, 1]), shape `(n, 3)`.
    fn _eval<'py>(&self, py: Python<'py>, cos: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let cos = cos.as_array().to_vec();
        let fresnel = self.inner;
        let flat: Vec<f64> = py.detach(move || cos.iter().flat_map(|&c| fresnel.eval(c).to_array()).collect());
        let n = flat.len() / 3;
        Ok(numpy::ndarray::Array2::from_shape_vec((n, 3), flat).map_err(value_error)?.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!("Fresnel.{}({:?})", self.inner.kind().name(), self.inner.parameters())
    }
}

/// A conductor BSDF of any registered model (beyond the paper).
#[pyclass(module = "aniso._aniso", frozen, subclass)]
pub struct Bsdf {
    inner: aniso::Bsdf,
}

#[pymethods]
impl Bsdf {
    /// A conductor with Schlick's Fresnel of `f0` (each component in [0, 1]).
    #[staticmethod]
    fn conductor(model: &Model, f0: (f32, f32, f32)) -> PyResult<Self> {
        Ok(Self { inner: aniso::Bsdf::conductor(model.inner, vec3(f0)).map_err(value_error)? })
    }

    /// A conductor of a measured metal (by name), with the exact Fresnel reflectance of its
    /// complex index of refraction.
    #[staticmethod]
    fn metal(model: &Model, name: &str) -> PyResult<Self> {
        Ok(Self { inner: aniso::Bsdf::metal(model.inner, metal(name)?) })
    }

    /// A conductor with any Fresnel term. `sample_visible=False` draws Takagi's facet normals
    /// with density `D cos` (the paper-exact sampler) instead of its visible normals, as
    /// Mitsuba's `roughconductor` names the choice; GGX always samples its visible normals.
    /// `energy_compensation=True` adds the lobe that keeps the energy of multiple scattering
    /// between facets (Takagi and GGX; Ohira's lobe has no facets).
    #[staticmethod]
    #[pyo3(signature = (model, fresnel, sample_visible = true, energy_compensation = false))]
    fn with_fresnel(model: &Model, fresnel: &Fresnel, sample_visible: bool, energy_compensation: bool) -> Self {
        let sampling = if sample_visible { FacetSampling::VisibleNormals } else { FacetSampling::Distribution };
        let scattering = if energy_compensation { Scattering::Compensated } else { Scattering::Single };
        let options = BsdfOptions::default().with_sampling(sampling).with_scattering(scattering);
        Self { inner: aniso::Bsdf::with_options(model.inner, fresnel.inner, options) }
    }

    /// Whether the facet normals are drawn from the visible normals.
    #[getter]
    fn sample_visible(&self) -> bool {
        self.inner.options().sampling == FacetSampling::VisibleNormals
    }

    /// Whether the energy of multiple scattering is compensated.
    #[getter]
    fn energy_compensation(&self) -> bool {
        self.inner.options().scattering == Scattering::Compensated
    }

    /// Its Fresnel term.
    #[getter]
    fn fresnel(&self) -> Fresnel {
        Fresnel { inner: *self.inner.fresnel() }
    }

    /// `F0` of each preset metal, by name.
    #[staticmethod]
    fn metals() -> Vec<(&'static str, (f32, f32, f32))> {
        aniso::Metal::ALL.iter().map(|m| (m.name(), m.f0().into())).collect()
    }

    /// `f(L, E)`, RGB, shape `(n, 3)`.
    fn _eval<'py>(
        &self,
        py: Python<'py>,
        points: [PyReadonlyArray2<'py, f32>; 4],
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let bsdf = &self.inner;
        let out = with_batch(py, points, |batch| {
            let mut out = Soa3Buf::zeros(batch.normal.x.len());
            bsdf.eval_batch(batch, out.as_soa_mut()).map(|()| out)
        })?;
        rows(py, &out)
    }

    /// `pdf(L | E)`, shape `(n,)`.
    fn _pdf<'py>(
        &self,
        py: Python<'py>,
        points: [PyReadonlyArray2<'py, f32>; 4],
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let bsdf = &self.inner;
        let out = with_batch(py, points, |batch| {
            let mut out = vec![0.0f32; batch.normal.x.len()];
            bsdf.pdf_batch(batch, &mut out).map(|()| out)
        })?;
        Ok(out.into_pyarray(py))
    }

    /// One sample per point for uniform `u` of shape `(n, 2)`: `(light, pdf, weight)`.
    #[allow(clippy::type_complexity)]
    fn _sample<'py>(
        &self,
        py: Python<'py>,
        normal: PyReadonlyArray2<'py, f32>,
        tangent: PyReadonlyArray2<'py, f32>,
        view: PyReadonlyArray2<'py, f32>,
        u1: PyReadonlyArray1<'py, f32>,
        u2: PyReadonlyArray1<'py, f32>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyArray1<f32>>, Bound<'py, PyArray2<f32>>)> {
        let (n, t, v) = (
            columns(normal.as_array(), "normal")?,
            columns(tangent.as_array(), "tangent")?,
            columns(view.as_array(), "view")?,
        );
        let (u1, u2) = (u1.as_array().to_vec(), u2.as_array().to_vec());
        let bsdf = &self.inner;
        let result = py.detach(|| {
            let count = n.len();
            let (mut light, mut weight, mut pdf) = (Soa3Buf::zeros(count), Soa3Buf::zeros(count), vec![0.0f32; count]);
            let input = SampleBatch { normal: n.as_soa(), tangent: t.as_soa(), view: v.as_soa(), u1: &u1, u2: &u2 };
            let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
            bsdf.sample_batch(&input, out).map(|()| (light, pdf, weight))
        });
        let (light, pdf, weight) = result.map_err(value_error)?;
        Ok((rows(py, &light)?, pdf.into_pyarray(py), rows(py, &weight)?))
    }
}

/// The model kind named `name` (a registry name or alias), or a `ValueError` naming the
/// parameter `parameter` and listing the names.
fn model_kind(name: &str, parameter: &str) -> PyResult<aniso::ModelKind> {
    aniso::ModelKind::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = aniso::ModelKind::ALL.iter().map(|k| k.name()).collect();
        PyValueError::new_err(format!("`{parameter}`: unknown model `{name}` (expected one of {})", names.join(", ")))
    })
}

/// The result of a fit between the models (`aniso::fit`): the fitted model, its residual (the
/// relative L2 difference of `f cos` averaged over the views), whether the optimizer
/// converged, and how many times the error was evaluated.
#[pyclass(module = "aniso._aniso", frozen, subclass)]
pub struct Fit {
    inner: aniso::Fit,
}

#[pymethods]
impl Fit {
    /// The fitted model (Takagi's `c` = 40, Ohira's `r` = 20 by convention).
    #[getter]
    fn model(&self) -> Model {
        Model { inner: self.inner.model }
    }

    /// `sqrt(E)` at the fitted model: 0 for the same lobe, about 1 for lobes that do not overlap.
    #[getter]
    fn residual(&self) -> f64 {
        self.inner.residual
    }

    /// Whether the optimizer converged; when not, the model is the best point it found.
    #[getter]
    fn converged(&self) -> bool {
        self.inner.converged
    }

    /// How many times the error was evaluated.
    #[getter]
    fn evaluations(&self) -> usize {
        self.inner.evaluations
    }

    /// Whether a fitted width lies at an end of the range a fit explores.
    #[getter]
    fn at_range_end(&self) -> bool {
        self.inner.at_range_end()
    }

    fn __repr__(&self) -> String {
        let fit = &self.inner;
        format!(
            "Fit({} {:?}, residual={:.4}, converged={}, evaluations={}, at_range_end={})",
            fit.model.kind().name(),
            fit.model.parameters().to_vec(),
            fit.residual,
            fit.converged,
            fit.evaluations,
            fit.at_range_end()
        )
    }
}

/// The model of kind `to` closest to `source`'s BSDF, from the half-width match or from
/// `start` (of kind `to`), with the GIL released.
#[pyfunction]
#[pyo3(signature = (source, to, start = None))]
fn fit(py: Python<'_>, source: &Model, to: &str, start: Option<&Model>) -> PyResult<Fit> {
    let kind = model_kind(to, "to")?;
    let source = source.inner;
    let start = match start {
        Some(start) if start.inner.kind() != kind => {
            return Err(PyValueError::new_err(format!(
                "`start` must be a {} model like `to`, got {}",
                kind.name(),
                start.inner.kind().name()
            )));
        }
        Some(start) => Some(start.inner),
        None => None,
    };
    let inner = py.detach(move || match start {
        Some(start) => aniso::fit::fit_from(&source, &start),
        None => aniso::fit::fit(&source, kind),
    });
    Ok(Fit { inner })
}

/// The model named `model` for OpenPBR's `specular_roughness` and
/// `specular_roughness_anisotropy` (each in [0, 1]): GGX by OpenPBR's mapping, the others by
/// their fit to that GGX, with the GIL released.
#[pyfunction]
#[pyo3(signature = (model, roughness, anisotropy = 0.0))]
fn openpbr(py: Python<'_>, model: &str, roughness: f32, anisotropy: f32) -> PyResult<Fit> {
    let kind = model_kind(model, "model")?;
    let inner = py.detach(move || aniso::fit::openpbr(kind, roughness, anisotropy)).map_err(value_error)?;
    Ok(Fit { inner })
}

/// The residual of `b` against `a` (not symmetric: the quadrature and the normalization are
/// `a`'s), with the GIL released.
#[pyfunction]
fn fit_residual(py: Python<'_>, a: &Model, b: &Model) -> f64 {
    let (a, b) = (a.inner, b.inner);
    py.detach(move || aniso::fit::residual(&a, &b))
}

/// The compiled module.
#[pymodule]
fn _aniso(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_class::<Material>()?;
    m.add_class::<Field>()?;
    m.add_class::<Fresnel>()?;
    m.add_class::<Bsdf>()?;
    m.add_class::<Fit>()?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(openpbr, m)?)?;
    m.add_function(wrap_pyfunction!(fit_residual, m)?)?;
    m.add("FIT_TAKAGI_C", aniso::fit::TAKAGI_C)?;
    m.add("FIT_OHIRA_R", aniso::fit::OHIRA_R)?;
    m.add("FIT_VIEWS", aniso::fit::VIEWS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
