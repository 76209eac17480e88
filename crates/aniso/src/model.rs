//! The one list of models: [`ModelKind`] names them and [`Specular`] holds one with its
//! parameters. Adding a model means a module of its own, a variant here, and an arm in each
//! `match` below; every renderer, the command line, the figures, the scene file and the C ABI
//! take their list from here.

use glam::Vec3;

use crate::error::ParamError;
use crate::frame::Frame;
use crate::lanes::{Lanes, V3};
use crate::microfacet::Microfacet;
use crate::ohira::Ohira;
use crate::point::{Kernel, Point, point};

/// Which model, without its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelKind {
    /// The paper's microfacet model, eq. 9.
    Takagi,
    /// Ohira's model, eq. 5.
    Ohira,
}

impl ModelKind {
    /// Every model, in the order figures and files list them.
    pub const ALL: [ModelKind; 2] = [ModelKind::Takagi, ModelKind::Ohira];

    /// The model's name in file names, options and scene files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Takagi => "microfacet",
            Self::Ohira => "ohira",
        }
    }

    /// The model named `name` (as [`Self::name`] spells it).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|kind| kind.name() == name)
    }

    /// The names of its three parameters, as the paper writes them: `a, b, c` (eq. 6) or
    /// `p, q, r` (eq. 5).
    pub fn parameter_names(self) -> [&'static str; 3] {
        match self {
            Self::Takagi => ["a", "b", "c"],
            Self::Ohira => ["p", "q", "r"],
        }
    }

    /// The paper's equation of the specular factor.
    pub fn equation(self) -> &'static str {
        match self {
            Self::Takagi => "eq. 9",
            Self::Ohira => "eq. 5",
        }
    }

    /// The paper's parameters for this model: `(a, b, c) = (1, 4, 40)` of figure 26, and
    /// Ohira's lobe matched to it, `(p, q, r) = (1, 4, 20)`.
    pub fn paper_model(self) -> Specular {
        match self {
            Self::Takagi => Specular::Takagi(Microfacet::default()),
            Self::Ohira => Specular::Ohira(Ohira::default()),
        }
    }

    /// The model with these parameters (in the order of [`Self::parameter_names`]).
    pub fn with_parameters(self, [x, y, z]: [f32; 3]) -> Result<Specular, ParamError> {
        match self {
            Self::Takagi => Microfacet::new(x, y, z).map(Specular::Takagi),
            Self::Ohira => Ohira::new(x, y, z).map(Specular::Ohira),
        }
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The specular factor of eq. 7: the paper's `phi(H)` or, for comparison, Ohira's chord.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Specular {
    /// The proposed microfacet model, eq. 9.
    Takagi(Microfacet),
    /// Ohira's model, eq. 5.
    Ohira(Ohira),
}

impl Specular {
    /// The model's value for a built frame and unit light and view directions.
    #[inline]
    pub fn eval_in_frame(&self, frame: &Frame, light: Vec3, view: Vec3) -> f32 {
        match self {
            Self::Takagi(model) => model.eval_in_frame(frame, light, view),
            Self::Ohira(model) => model.eval_in_frame(frame, light, view),
        }
    }

    /// The model's value at a shading point (see [`Microfacet::eval`], [`Ohira::eval`]).
    #[inline]
    pub fn eval(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
        Kernel::point(self, normal, tangent, light, view)[0]
    }

    /// An upper bound of the factor for any direction and any parameters: `2 max(a, b, c)`
    /// (`2 max(p, q, r)`). It is the peak [`Self::peak`] in the paper's regime `a, b <= c`.
    pub fn bound(&self) -> f64 {
        match self {
            Self::Takagi(m) => 2.0 * f64::from(m.a().max(m.b()).max(m.c())),
            Self::Ohira(m) => 2.0 * f64::from(m.p().max(m.q()).max(m.r())),
        }
    }

    /// The largest value the lobe reaches in the paper's regime: `2c` (eq. 9) or `2r` (eq. 5).
    pub fn peak(&self) -> f32 {
        match self {
            Self::Takagi(model) => model.two_c,
            Self::Ohira(model) => model.two_r,
        }
    }
}

impl Specular {
    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            Self::Takagi(_) => ModelKind::Takagi,
            Self::Ohira(_) => ModelKind::Ohira,
        }
    }

    /// Its three parameters, in the order of [`ModelKind::parameter_names`].
    pub fn parameters(&self) -> [f32; 3] {
        match self {
            Self::Takagi(m) => [m.a(), m.b(), m.c()],
            Self::Ohira(m) => [m.p(), m.q(), m.r()],
        }
    }

    /// The lane form of the model (see [`crate::point`]).
    #[inline(always)]
    pub(crate) fn lanes<S: Lanes>(&self, p: &Point<S>) -> S {
        match self {
            Self::Takagi(model) => model.lanes(p),
            Self::Ohira(model) => model.lanes(p),
        }
    }
}

/// One parameter set for every model, one slot per [`ModelKind`]: what a renderer or a scene
/// file holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSet([Specular; ModelKind::ALL.len()]);

impl ModelSet {
    /// Every model with the paper's parameters ([`ModelKind::paper_model`]).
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
        self.0[kind as usize]
    }

    /// Replaces the model of `model`'s kind.
    pub fn set(&mut self, model: Specular) {
        self.0[model.kind() as usize] = model;
    }

    /// The microfacet model.
    pub fn microfacet(&self) -> Microfacet {
        match self.get(ModelKind::Takagi) {
            Specular::Takagi(model) => model,
            Specular::Ohira(_) => unreachable!("the microfacet slot holds the microfacet model"),
        }
    }

    /// Ohira's model.
    pub fn ohira(&self) -> Ohira {
        match self.get(ModelKind::Ohira) {
            Specular::Ohira(model) => model,
            Specular::Takagi(_) => unreachable!("the Ohira slot holds Ohira's model"),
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

    #[test]
    fn names_round_trip_and_parameters_build_the_model() {
        for kind in ModelKind::ALL {
            assert_eq!(ModelKind::from_name(kind.name()), Some(kind));
            let model = kind.with_parameters([1.0, 4.0, 40.0]).unwrap();
            assert_eq!((model.kind(), model.parameters()), (kind, [1.0, 4.0, 40.0]));
            let error = kind.with_parameters([1.0, 0.0, 40.0]).unwrap_err().to_string();
            assert!(error.contains(&format!("`{}`", kind.parameter_names()[1])), "{error}");
        }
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
        assert_eq!(matched.get(ModelKind::Ohira).parameters(), [0.5, 2.0, 30.0]);
    }
}
