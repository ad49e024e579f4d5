//! A system file's model as an [`analytic::DynModel`]: its sizes are known only at run time.

use std::sync::Arc;

use analytic::info::{ModelInfo, SamplingBox};
use analytic::{DynModel, Method, ModelError, Params, Stepper, Tolerance};

use crate::expr::{Compiled, ExprError, Sym};
use crate::file::{Located, SystemFile};
use crate::integrate::{FileStep, padded_reference};
use crate::lagrangian::LagrangianField;
use crate::tape::Tape;

/// The compiled expressions of one file at one set of parameter values.
#[derive(Debug)]
pub(crate) struct Inner {
    pub info: &'static ModelInfo,
    pub f: Vec<Compiled>,
    /// `f` as one program.
    pub tape: Tape,
    pub energy: Option<Compiled>,
    pub energy_scale: f64,
    pub sample: Vec<(f64, f64)>,
    pub outputs: Vec<Compiled>,
}

/// A system file's model: variant `file` evaluates the file's `f`, variant `lagrangian` the
/// equations of motion derived from its `[lagrangian]`. Cloning shares the compiled code.
#[derive(Debug, Clone)]
pub struct FileModel {
    pub(crate) inner: Arc<Inner>,
    pub(crate) lagrangian: Option<Arc<LagrangianField>>,
    use_lagrangian: bool,
}

type CompileError<'a> = (String, &'a Located, ExprError);

impl FileModel {
    /// Compiles every expression of `file` with `params` folded in.
    pub(crate) fn compile<'a>(
        file: &'a SystemFile,
        params: &Params,
    ) -> Result<FileModel, CompileError<'a>> {
        let info = file.info();
        let known = file.known();
        let resolve = file.resolver(params);
        let comp = |field: String, loc: &'a Located, r: &dyn Fn(&str) -> Option<Sym>| {
            loc.expr.compile(r, &known).map_err(|e| (field, loc, e))
        };
        let f = file
            .f
            .iter()
            .enumerate()
            .map(|(i, l)| comp(format!("model.f[{}]", info.states[i].name), l, &resolve))
            .collect::<Result<Vec<_>, _>>()?;
        // Energy and L are functions of the state (and parameters) only.
        let state_only = |name: &str| match resolve(name) {
            Some(Sym::Input(_) | Sym::Time) => None,
            s => s,
        };
        let energy = file
            .energy
            .as_ref()
            .map(|l| comp("model.energy".into(), l, &state_only))
            .transpose()?;
        let params_only = |name: &str| match resolve(name) {
            Some(Sym::Const(v)) => Some(Sym::Const(v)),
            _ => None,
        };
        let energy_scale = match &file.energy_scale {
            Some(l) => {
                let c = comp("model.energy_scale".into(), l, &params_only)?;
                c.eval::<f64>(&[], &[], 0.0)
            }
            None => 1.0,
        };
        let outputs = file
            .outputs
            .iter()
            .enumerate()
            .map(|(i, l)| comp(format!("model.outputs[{i}]"), l, &resolve))
            .collect::<Result<Vec<_>, _>>()?;
        let lagrangian = match &file.lagrangian {
            None => None,
            Some(src) => {
                let l = comp("lagrangian.L".into(), &src.l, &state_only)?;
                let q = src
                    .q
                    .iter()
                    .enumerate()
                    .map(|(i, l)| {
                        comp(
                            format!("lagrangian.Q[{}]", info.states[src.coords[i]].name),
                            l,
                            &resolve,
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Some(Arc::new(LagrangianField {
                    l,
                    q,
                    coords: src.coords.clone(),
                    vels: src.vels.clone(),
                }))
            }
        };
        Ok(FileModel {
            inner: Arc::new(Inner {
                info,
                tape: Tape::new(&f),
                f,
                energy,
                energy_scale,
                sample: file.sample.clone(),
                outputs,
            }),
            lagrangian,
            use_lagrangian: false,
        })
    }

    /// Switches `f` to the Lagrangian's equations of motion.
    pub(crate) fn use_lagrangian(&mut self) {
        self.use_lagrangian = self.lagrangian.is_some();
    }

    pub(crate) fn f_compiled(&self) -> &[Compiled] {
        &self.inner.f
    }

    /// Instructions of the program computing `f` (after sharing common subexpressions).
    pub fn tape_len(&self) -> usize {
        self.inner.tape.len()
    }

    /// The Lagrangian's field, when the file has one.
    pub fn lagrangian(&self) -> Option<&LagrangianField> {
        self.lagrangian.as_deref()
    }

    /// `dx = f(t, x, u)` of the chosen variant, without a virtual call.
    #[inline]
    pub fn eval_f(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        match (&self.lagrangian, self.use_lagrangian) {
            (Some(l), true) => l.field(t, x, u, dx),
            _ => self.inner.tape.eval(x, u, t, dx),
        }
    }
}

impl DynModel for FileModel {
    fn info(&self) -> &'static ModelInfo {
        self.inner.info
    }

    fn f(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.eval_f(t, x, u, dx);
    }

    fn output(&self, x: &[f64], u: &[f64], y: &mut [f64]) {
        for (y, e) in y.iter_mut().zip(&self.inner.outputs) {
            *y = e.eval(x, u, 0.0);
        }
    }

    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.inner.energy.as_ref().map(|e| e.eval(x, &[], 0.0))
    }

    fn energy_scale(&self) -> f64 {
        self.inner.energy_scale
    }

    fn check_state(&self, x: &[f64]) -> Result<(), ModelError> {
        self.inner.info.check_state_vector(x)
    }

    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: self.inner.sample.clone(),
            inputs: vec![(-1.0, 1.0); self.inner.info.m()],
        }
    }

    fn whole_states(&self) -> bool {
        false
    }

    fn integrator(&self, method: Method, dt: f64, substeps: usize) -> Box<dyn Stepper> {
        Box::new(FileStep::new(self.clone(), method, dt, substeps))
    }

    fn reference(&self, dt: f64, tol: Tolerance) -> Box<dyn Stepper> {
        padded_reference(self.clone(), dt, tol)
    }

    fn clone_box(&self) -> Box<dyn DynModel> {
        Box::new(self.clone())
    }
}
