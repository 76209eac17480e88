//! The registry of models: [`ModelKind`] names them, [`MODELS`] describes each (names,
//! parameters with their domains and defaults, the equation, the forms it has), and
//! [`Specular`] holds one with its parameters. Every renderer, the command line, the figures,
//! the scene file, the C ABI and the Python package take their list of models from here.
//!
//! Adding a model: its folder `crates/aniso/src/<model>/` (parameters, textbook and lane forms,
//! its `Distribution` or `MirrorLobe` for the BSDF), a variant here, its row in [`MODELS`], and
//! the arms of the `match`es below (the compiler lists them).

use glam::Vec3;

use crate::bsdf::FacetSampling;
use crate::error::ParamError;
use crate::frame::Frame;
use crate::ggx::{Ggx, GgxDistribution};
use crate::lanes::{Lanes, V3};
use crate::microfacet::Microfacet;
use crate::microfacet::distribution::TakagiDistribution;
use crate::ohira::Ohira;
use crate::ohira::lobe::OhiraMirrorLobe;
use crate::point::{Kernel, Point, point, zero};
use crate::reflection::Visit;
use crate::reflection::conductor::Conductor;
use crate::reflection::mirror::AboutMirror;

/// Which model, without its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelKind {
    /// The paper's microfacet model, eq. 9 (Takagi et al.).
    Takagi,
    /// Ohira's model, eq. 5.
    Ohira,
    /// Anisotropic GGX (Trowbridge-Reitz), for comparison.
    Ggx,
}

/// The most parameters a model has (the C ABI's descriptor holds this many).
pub const MAX_PARAMETERS: usize = 8;

/// One parameter of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterInfo {
    /// Its name, as the paper (or the model's source) writes it.
    pub name: &'static str,
    /// What it controls.
    pub meaning: &'static str,
    /// The domain the constructor accepts for this parameter alone (it may also refuse
    /// combinations whose ratios overflow `f32`).
    pub min: f32,
    /// The domain's upper end.
    pub max: f32,
    /// The range worth exploring, for sliders and fits.
    pub typical: (f32, f32),
    /// The paper's value (the default).
    pub default: f32,
}

/// Which forms a model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Forms {
    /// A local-shading factor for eq. 7 (`phi(H)`, `psi`): the direct renderer and
    /// [`crate::Material`].
    pub local_shading: bool,
    /// A BSDF ([`crate::Bsdf`]): the path tracer.
    pub bsdf: bool,
}

/// A model's description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// Which model.
    pub kind: ModelKind,
    /// Its name in options, scene files and the APIs.
    pub name: &'static str,
    /// Other names accepted for it.
    pub aliases: &'static [&'static str],
    /// Its name in output file names, image labels and the lines that scripts read.
    pub label: &'static str,
    /// A one-line description.
    pub title: &'static str,
    /// The equation it implements.
    pub equation: &'static str,
    /// Its parameters, in order.
    pub parameters: &'static [ParameterInfo],
    /// The forms it has.
    pub forms: Forms,
}

/// A parameter that must be finite and > 0.
const fn positive(name: &'static str, meaning: &'static str, typical: (f32, f32), default: f32) -> ParameterInfo {
    ParameterInfo { name, meaning, min: f32::MIN_POSITIVE, max: f32::MAX, typical, default }
}

/// Every model, in the order figures and files list them; row `i` describes the kind whose
/// [`ModelKind::index`] is `i`.
pub static MODELS: [ModelInfo; 3] = [
    ModelInfo {
        kind: ModelKind::Takagi,
        name: "takagi",
        aliases: &["microfacet"],
        label: "microfacet",
        title: "the paper's microfacet model: the chord phi(H) of an ellipsoid tangent to the surface",
        equation: "eq. 9",
        parameters: &[
            positive("a", "ellipsoid semi-axis along the scratches", (0.1, 40.0), 1.0),
            positive("b", "ellipsoid semi-axis across the scratches", (0.1, 40.0), 4.0),
            positive("c", "ellipsoid semi-axis along the normal", (1.0, 100.0), 40.0),
        ],
        forms: Forms { local_shading: true, bsdf: true },
    },
    ModelInfo {
        kind: ModelKind::Ohira,
        name: "ohira",
        aliases: &[],
        label: "ohira",
        title: "Ohira's model: an ellipsoid lobe about the mirror direction R",
        equation: "eq. 5",
        parameters: &[
            positive("p", "lobe semi-axis along the scratches", (0.1, 40.0), 1.0),
            positive("q", "lobe semi-axis across the scratches", (0.1, 40.0), 4.0),
            positive("r", "lobe semi-axis along R", (1.0, 100.0), 20.0),
        ],
        forms: Forms { local_shading: true, bsdf: true },
    },
    ModelInfo {
        kind: ModelKind::Ggx,
        name: "ggx",
        aliases: &["trowbridge-reitz"],
        label: "ggx",
        title: "anisotropic GGX (Trowbridge-Reitz) with Smith's height-correlated masking",
        equation: "GGX D with closed-form Lambda",
        parameters: &[
            ParameterInfo {
                name: "alpha_u",
                meaning: "roughness along the scratches",
                min: Ggx::MIN_ALPHA,
                max: Ggx::MAX_ALPHA,
                typical: (0.01, 1.0),
                default: 0.05,
            },
            ParameterInfo {
                name: "alpha_v",
                meaning: "roughness across the scratches",
                min: Ggx::MIN_ALPHA,
                max: Ggx::MAX_ALPHA,
                typical: (0.01, 1.0),
                default: 0.3,
            },
        ],
        forms: Forms { local_shading: false, bsdf: true },
    },
];

// Row i describes the kind of index i.
const _: () = {
    let mut i = 0;
    while i < MODELS.len() {
        assert!(MODELS[i].kind.index() == i && MODELS[i].parameters.len() <= MAX_PARAMETERS);
        i += 1;
    }
};

impl ModelKind {
    /// Every model, in the order of [`MODELS`].
    pub const ALL: [ModelKind; MODELS.len()] = {
        let mut all = [ModelKind::Takagi; MODELS.len()];
        let mut i = 0;
        while i < MODELS.len() {
            all[i] = MODELS[i].kind;
            i += 1;
        }
        all
    };

    /// Its row in [`MODELS`].
    pub const fn index(self) -> usize {
        match self {
            Self::Takagi => 0,
            Self::Ohira => 1,
            Self::Ggx => 2,
        }
    }

    /// Its description.
    pub fn info(self) -> &'static ModelInfo {
        &MODELS[self.index()]
    }

    /// Its name in options, scene files and the APIs.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Its name in output file names, image labels and the lines that scripts read.
    pub fn label(self) -> &'static str {
        self.info().label
    }

    /// The model named `name`: its name or one of its aliases.
    pub fn from_name(name: &str) -> Option<Self> {
        MODELS.iter().find(|info| info.name == name || info.aliases.contains(&name)).map(|info| info.kind)
    }

    /// The names of its parameters, in order.
    pub fn parameter_names(self) -> impl Iterator<Item = &'static str> {
        self.info().parameters.iter().map(|parameter| parameter.name)
    }

    /// The equation it implements.
    pub fn equation(self) -> &'static str {
        self.info().equation
    }

    /// Whether it has eq. 7's local-shading form.
    pub fn has_local_shading(self) -> bool {
        self.info().forms.local_shading
    }

    /// The models with the local-shading form, in order.
    pub fn local_shading() -> impl Iterator<Item = ModelKind> {
        Self::ALL.into_iter().filter(|kind| kind.has_local_shading())
    }

    /// The model with its default parameters: the paper's `(a, b, c) = (1, 4, 40)` of figure
    /// 26, Ohira's lobe matched to it, `(p, q, r) = (1, 4, 20)`, and GGX's brushed metal.
    pub fn paper_model(self) -> Specular {
        match self {
            Self::Takagi => Specular::Takagi(Microfacet::default()),
            Self::Ohira => Specular::Ohira(Ohira::default()),
            Self::Ggx => Specular::Ggx(Ggx::default()),
        }
    }

    /// The model with these parameters (in the order of [`ModelInfo::parameters`]); a count
    /// other than the model's is an error naming the first missing or extra parameter.
    pub fn with_parameters(self, parameters: &[f32]) -> Result<Specular, ParamError> {
        let info = self.info();
        if parameters.len() != info.parameters.len() {
            return Err(ParamError::Count {
                model: info.name,
                expected: info.parameters.len(),
                found: parameters.len(),
            });
        }
        match (self, parameters) {
            (Self::Takagi, &[a, b, c]) => Microfacet::new(a, b, c).map(Specular::Takagi),
            (Self::Ohira, &[p, q, r]) => Ohira::new(p, q, r).map(Specular::Ohira),
            (Self::Ggx, &[alpha_u, alpha_v]) => Ggx::new(alpha_u, alpha_v).map(Specular::Ggx),
            _ => unreachable!("the count was checked against the registry"),
        }
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A model with its parameters: for the models with the local-shading form, the specular
/// factor of eq. 7 (the paper's `phi(H)` or Ohira's chord).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Specular {
    /// The proposed microfacet model, eq. 9.
    Takagi(Microfacet),
    /// Ohira's model, eq. 5.
    Ohira(Ohira),
    /// Anisotropic GGX (a BSDF only).
    Ggx(Ggx),
}

/// A model's parameters as a short list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    values: [f32; MAX_PARAMETERS],
    count: usize,
}

impl std::ops::Deref for Parameters {
    type Target = [f32];
    fn deref(&self) -> &[f32] {
        &self.values[..self.count]
    }
}

impl Parameters {
    fn of(given: &[f32]) -> Self {
        let mut values = [0.0; MAX_PARAMETERS];
        values[..given.len()].copy_from_slice(given);
        Self { values, count: given.len() }
    }
}

impl Specular {
    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            Self::Takagi(_) => ModelKind::Takagi,
            Self::Ohira(_) => ModelKind::Ohira,
            Self::Ggx(_) => ModelKind::Ggx,
        }
    }

    /// Its parameters, in the order of [`ModelInfo::parameters`].
    pub fn parameters(&self) -> Parameters {
        match self {
            Self::Takagi(m) => Parameters::of(&[m.a(), m.b(), m.c()]),
            Self::Ohira(m) => Parameters::of(&[m.p(), m.q(), m.r()]),
            Self::Ggx(m) => Parameters::of(&[m.alpha_u(), m.alpha_v()]),
        }
    }

    /// The local-shading factor for a built frame and unit light and view directions; 0 for
    /// a model without that form ([`ModelKind::has_local_shading`]).
    #[inline]
    pub fn eval_in_frame(&self, frame: &Frame, light: Vec3, view: Vec3) -> f32 {
        match self {
            Self::Takagi(model) => model.eval_in_frame(frame, light, view),
            Self::Ohira(model) => model.eval_in_frame(frame, light, view),
            Self::Ggx(_) => 0.0,
        }
    }

    /// The local-shading factor at a shading point (see [`Microfacet::eval`], [`Ohira::eval`]);
    /// 0 for a model without that form.
    #[inline]
    pub fn eval(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
        Kernel::point(self, normal, tangent, light, view)[0]
    }

    /// An upper bound of the local-shading factor for any direction and any parameters:
    /// `2 max(a, b, c)` (`2 max(p, q, r)`); GGX's peak `D`.
    pub fn bound(&self) -> f64 {
        match self {
            Self::Takagi(m) => 2.0 * f64::from(m.a().max(m.b()).max(m.c())),
            Self::Ohira(m) => 2.0 * f64::from(m.p().max(m.q()).max(m.r())),
            Self::Ggx(m) => f64::from(m.peak()),
        }
    }

    /// The largest value the lobe reaches in the paper's regime: `2c` (eq. 9) or `2r` (eq. 5);
    /// GGX's `D` at the normal.
    pub fn peak(&self) -> f32 {
        match self {
            Self::Takagi(model) => model.two_c,
            Self::Ohira(model) => model.two_r,
            Self::Ggx(model) => model.peak(),
        }
    }

    /// The lane form of the local-shading factor (see [`crate::point`]).
    #[inline(always)]
    pub(crate) fn lanes<S: Lanes>(&self, p: &Point<S>) -> S {
        match self {
            Self::Takagi(model) => model.lanes(p),
            Self::Ohira(model) => model.lanes(p),
            Self::Ggx(_) => zero(),
        }
    }

    /// The model's BSDF shape with its tables, its facet normals drawn by `sampling` (Takagi's;
    /// GGX draws its visible normals in closed form, Ohira's lobe has no facets).
    pub(crate) fn reflector(&self, sampling: FacetSampling) -> Reflector {
        match self {
            Self::Takagi(model) => {
                let visible = sampling == FacetSampling::VisibleNormals;
                Reflector::Takagi(Conductor(TakagiDistribution::new(model, visible)))
            }
            Self::Ohira(model) => Reflector::Ohira(AboutMirror(OhiraMirrorLobe::new(model))),
            Self::Ggx(model) => Reflector::Ggx(Conductor(GgxDistribution::new(model))),
        }
    }
}

/// A model's BSDF shape: the one place that turns a model into the type the BSDF runs.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Reflector {
    Takagi(Conductor<TakagiDistribution>),
    Ohira(AboutMirror<OhiraMirrorLobe>),
    Ggx(Conductor<GgxDistribution>),
}

impl Reflector {
    /// Runs `visit` on the shape.
    #[inline]
    pub(crate) fn visit<V: Visit>(&self, visit: V) -> V::Output {
        match self {
            Self::Takagi(reflection) => visit.visit(reflection),
            Self::Ohira(reflection) => visit.visit(reflection),
            Self::Ggx(reflection) => visit.visit(reflection),
        }
    }
}

/// One parameter set for every model, one slot per [`ModelKind`]: what a renderer or a scene
/// file holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSet([Specular; ModelKind::ALL.len()]);

impl ModelSet {
    /// Every model with its default parameters ([`ModelKind::paper_model`]).
    pub fn paper() -> Self {
        Self(ModelKind::ALL.map(ModelKind::paper_model))
    }

    /// A microfacet model and Ohira's lobe matched to it ([`Ohira::matched_to`]).
    pub fn matched(microfacet: Microfacet) -> Result<Self, ParamError> {
        let mut set = Self::paper();
        set.set(Specular::Takagi(microfacet));
        set.set(Specular::Ohira(Ohira::matched_to(&microfacet)?));
        Ok(set)
    }

    /// The model of `kind`.
    pub fn get(&self, kind: ModelKind) -> Specular {
        self.0[kind.index()]
    }

    /// Replaces the model of `model`'s kind.
    pub fn set(&mut self, model: Specular) {
        self.0[model.kind().index()] = model;
    }

    /// The microfacet model.
    pub fn microfacet(&self) -> Microfacet {
        match self.get(ModelKind::Takagi) {
            Specular::Takagi(model) => model,
            _ => unreachable!("the Takagi slot holds the microfacet model"),
        }
    }

    /// Ohira's model.
    pub fn ohira(&self) -> Ohira {
        match self.get(ModelKind::Ohira) {
            Specular::Ohira(model) => model,
            _ => unreachable!("the Ohira slot holds Ohira's model"),
        }
    }
}

impl Default for ModelSet {
    fn default() -> Self {
        Self::paper()
    }
}

impl Kernel<1> for Specular {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [Specular::lanes(self, &point(normal, tangent, light, view))]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lists every variant through an exhaustive `match`: a new variant fails to compile here
    /// until it is listed, and the assertions below then fail until its row is in [`MODELS`].
    fn every_variant() -> Vec<ModelKind> {
        let listed = |kind: ModelKind| match kind {
            ModelKind::Takagi | ModelKind::Ohira | ModelKind::Ggx => kind,
        };
        [ModelKind::Takagi, ModelKind::Ohira, ModelKind::Ggx].into_iter().map(listed).collect()
    }

    #[test]
    fn every_variant_has_its_row_in_the_registry() {
        let variants = every_variant();
        assert_eq!(variants.len(), MODELS.len());
        for kind in variants {
            assert_eq!(kind.info().kind, kind);
            assert!(ModelKind::ALL.contains(&kind), "{kind:?} is missing from ModelKind::ALL");
            let defaults: Vec<f32> = kind.info().parameters.iter().map(|p| p.default).collect();
            assert_eq!(kind.with_parameters(&defaults).unwrap(), kind.paper_model(), "{kind:?}: defaults");
            for p in kind.info().parameters {
                assert!(p.min <= p.typical.0 && p.typical.0 < p.typical.1 && p.typical.1 <= p.max, "{kind:?} {p:?}");
                assert!((p.typical.0..=p.typical.1).contains(&p.default), "{kind:?} {p:?}");
            }
        }
    }

    #[test]
    fn names_and_aliases_round_trip_and_parameters_build_the_model() {
        for kind in ModelKind::ALL {
            assert_eq!(ModelKind::from_name(kind.name()), Some(kind));
            for alias in kind.info().aliases {
                assert_eq!(ModelKind::from_name(alias), Some(kind));
            }
            let defaults: Vec<f32> = kind.info().parameters.iter().map(|p| p.default).collect();
            let model = kind.with_parameters(&defaults).unwrap();
            assert_eq!((model.kind(), &*model.parameters()), (kind, &defaults[..]));
            let mut bad = defaults.clone();
            bad[1] = 0.0;
            let error = kind.with_parameters(&bad).unwrap_err().to_string();
            let second = kind.parameter_names().nth(1).unwrap();
            assert!(error.contains(&format!("`{second}`")), "{error}");
            let error = kind.with_parameters(&defaults[1..]).unwrap_err().to_string();
            assert!(error.contains(kind.name()) && error.contains("parameters"), "{error}");
        }
        assert_eq!(ModelKind::from_name("microfacet"), Some(ModelKind::Takagi));
        assert_eq!(ModelKind::Takagi.label(), "microfacet");
        assert_eq!(ModelKind::from_name("phong"), None);
    }

    #[test]
    fn a_model_set_keeps_one_model_per_slot() {
        let mut set = ModelSet::paper();
        for kind in ModelKind::ALL {
            assert_eq!(set.get(kind).kind(), kind);
        }
        set.set(Specular::Ohira(Ohira::new(2.0, 3.0, 5.0).unwrap()));
        assert_eq!(set.ohira().r(), 5.0);
        assert_eq!(set.microfacet(), Microfacet::default());
        let matched = ModelSet::matched(Microfacet::new(0.5, 2.0, 60.0).unwrap()).unwrap();
        assert_eq!(&*matched.get(ModelKind::Ohira).parameters(), &[0.5, 2.0, 30.0]);
    }
}
