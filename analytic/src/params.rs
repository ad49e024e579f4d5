//! Validated parameter values of a model, in the order of [`ModelInfo::params`].

use crate::error::ModelError;
use crate::info::{Domain, ModelInfo, names};

/// Parameter values of one model, in the order of its [`ModelInfo::params`], each finite (or
/// −∞ where the domain admits it) and inside its [`Domain`].
#[derive(Debug, Clone)]
pub struct Params {
    info: &'static ModelInfo,
    values: Vec<f64>,
}

impl Params {
    /// The defaults of the model.
    pub fn defaults(info: &'static ModelInfo) -> Self {
        Params {
            info,
            values: info.params.iter().map(|p| p.default).collect(),
        }
    }

    /// The defaults with `overrides` (`(name, value)`, names as in the book) applied.
    ///
    /// Refuses unknown or repeated names, non-finite values (but −∞ for a
    /// [`Domain::MaxPlus`] entry) and values outside a
    /// parameter's domain, naming the parameter and the value.
    pub fn resolve(
        info: &'static ModelInfo,
        overrides: &[(String, f64)],
    ) -> Result<Self, ModelError> {
        let mut params = Self::defaults(info);
        for (k, (name, value)) in overrides.iter().enumerate() {
            if overrides[..k].iter().any(|(n, _)| n == name) {
                return Err(ModelError::DuplicateParam { name: name.clone() });
            }
            params.set(name, *value)?;
        }
        Ok(params)
    }

    /// Sets one parameter, checking the name, finite-ness (−∞ passes where the domain admits
    /// it: [`Domain::MaxPlus`]) and domain.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        let index = self.index(name)?;
        let spec = &self.info.params[index];
        let out_of_domain = |allowed: &str| ModelError::OutOfDomain {
            field: format!("parameter {name}"),
            value,
            allowed: format!("{allowed} ({})", spec.doc),
        };
        if !value.is_finite() && !spec.domain.admits_non_finite(value) {
            // The max-plus domain says which non-finite value it takes; the others want a number.
            return Err(match (spec.domain, spec.domain.check(value)) {
                (Domain::MaxPlus, Err(allowed)) => out_of_domain(allowed),
                _ => ModelError::NonFinite {
                    field: format!("parameter {name}"),
                    value,
                },
            });
        }
        spec.domain.check(value).map_err(out_of_domain)?;
        spec.check_range(value)
            .map_err(|allowed| out_of_domain(&allowed))?;
        self.values[index] = value;
        Ok(())
    }

    fn index(&self, name: &str) -> Result<usize, ModelError> {
        self.info
            .params
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| ModelError::UnknownParam {
                system: self.info.id,
                name: name.to_string(),
                allowed: names(self.info.params.iter().map(|p| p.name)),
            })
    }

    /// The value of a parameter by its ASCII name.
    ///
    /// # Panics
    /// If the model has no such parameter: names are fixed at compile time, so this is a
    /// programming error caught by each model's tests.
    pub fn get(&self, name: &str) -> f64 {
        match self.index(name) {
            Ok(i) => self.values[i],
            Err(e) => panic!("{e}"),
        }
    }

    /// The values in [`ModelInfo::params`] order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// `(name, value)` pairs in the book's order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.info
            .params
            .iter()
            .zip(&self.values)
            .map(|(p, &v)| (p.name, v))
    }

    /// The model these parameters belong to.
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }
}

impl PartialEq for Params {
    fn eq(&self, other: &Self) -> bool {
        self.info.id == other.info.id && self.values == other.values
    }
}
