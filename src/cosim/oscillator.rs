//! Oscillator: a damped mass–spring oscillator, $m \ddot x + c \dot x + k x = F$, the smallest model behind the
//! FMI layer. It is registered as an example ([`super::registry`]): compiled into the FMI binary, packaged only on
//! request (`biped-cosim fmu --model Oscillator`), and its closed-form solution lets a host test check the whole
//! chain (declarations, modelDescription, packaging, the FMI calls, sub-steps) against an independent formula.
//!
//! Inside a communication step the force input is held at its value at the start of the step and the state is
//! integrated by classical RK4 with equal sub-steps of at most [`MAX_SUBSTEP`] and at most [`RATE_STEP`] over the
//! fastest rate of the system, $r = c/m + \sqrt{k/m}$: RK4's global error is of order $(r\,dt)^4\,r t / 120$ of
//! the amplitude, below 1e-10 while $r t \le 10^4$.
use super::error::CosimError;
use super::model::{CosimModel, Model, Resource, StepOutcome, Values};
use super::state::{StateReader, StateWriter};
use super::vars::{DefaultExperiment, ModelInfo, Real};
use std::path::Path;
use std::sync::Arc;

/// Longest internal RK4 step (s).
pub const MAX_SUBSTEP: f64 = 1e-4;
/// Longest internal RK4 step over the inverse of the fastest rate of the system.
pub const RATE_STEP: f64 = 1e-3;

crate::declare_variables! {
    /// The variables of Oscillator, in value-reference order.
    pub struct OscillatorVars / OscillatorVrs (d) {
        /// Mass m.
        mass: Real = d.param("mass", "kg", 1.0, (Some(1e-6), Some(1e6)), "Mass m"),
        /// Spring stiffness k.
        stiffness: Real = d.param("stiffness", "N/m", 100.0, (Some(0.0), Some(1e9)), "Spring stiffness k"),
        /// Viscous damping c.
        damping: Real = d.param("damping", "N.s/m", 2.0, (Some(0.0), Some(1e9)), "Viscous damping coefficient c"),
        /// Initial position.
        x0: Real = d.param("x0", "m", 0.1, (None, None), "Initial position x(t0)"),
        /// Initial velocity.
        v0: Real = d.param("v0", "m/s", 0.0, (None, None), "Initial velocity of the mass at t0"),
        /// External force on the mass.
        force: Real = d.input("force", "N", 0.0, (None, None), "External force F on the mass (held over each communication step)"),
        /// Position.
        x: Real = d.output("x", "m", &[], "Position of the mass (0: spring relaxed)"),
        /// Velocity.
        v: Real = d.output("v", "m/s", &[], "Velocity of the mass"),
        /// Acceleration.
        a: Real = d.output("a", "m/s2", &[force.vr()], "Acceleration of the mass, (F - c v - k x) / m"),
    }
}

/// The oscillator instance.
pub struct Oscillator {
    info: Arc<ModelInfo>,
    vars: &'static OscillatorVars,
    values: Values,
    /// Position and velocity (m, m/s) once initialised.
    state: Option<[f64; 2]>,
}

impl Oscillator {
    /// (m, c, k) of the current parameters.
    fn coefficients(&self) -> (f64, f64, f64) {
        let (v, x) = (self.vars, &self.values);
        (v.mass.get(x), v.damping.get(x), v.stiffness.get(x))
    }

    fn acceleration(&self, [x, v]: [f64; 2], force: f64) -> f64 {
        let (m, c, k) = self.coefficients();
        (force - c * v - k * x) / m
    }

    fn write_outputs(&mut self) {
        let Some(s) = self.state else { return };
        let a = self.acceleration(s, self.vars.force.get(&self.values));
        let (v, x) = (self.vars, &mut self.values);
        v.x.set(x, s[0]);
        v.v.set(x, s[1]);
        v.a.set(x, a);
    }
}

impl Model for Oscillator {
    const IDENTIFIER: &'static str = "Oscillator";
    const DESCRIPTION: &'static str = "Damped mass-spring oscillator m x'' + c x' + k x = F (an example model with a closed-form solution).";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 5.0,
        tolerance: 1e-9,
        step_size: 1e-3,
    };
    const RESOURCE: Option<Resource> = None;
    type Vars = OscillatorVars;

    fn new(info: Arc<ModelInfo>, _resource_dir: &Path) -> Result<Self, CosimError> {
        let values = Values::from_starts(&info);
        Ok(Oscillator {
            info,
            vars: Self::vars(),
            values,
            state: None,
        })
    }

    fn equations() -> String {
        let v = Self::vars();
        format!(
            "<p>m x&#776; + c x&#775; + k x = F with m = <code>{m}</code>, c = <code>{c}</code>, \
             k = <code>{k}</code>, F = <code>{f}</code>, x(t<sub>0</sub>) = <code>{x0}</code>, \
             x&#775;(t<sub>0</sub>) = <code>{v0}</code>.</p>\n<ul>\n<li>F is held over each communication step; the \
             state is integrated by RK4 with equal sub-steps of at most {MAX_SUBSTEP} s and {RATE_STEP} / (c/m + \
             &radic;(k/m)).</li>\n<li>Free response (F = 0, &zeta; = c / (2 &radic;(k m)) &lt; 1, &omega; = \
             &radic;(k/m), &omega;<sub>d</sub> = &omega; &radic;(1 &minus; &zeta;&sup2;)): x(t) = \
             e<sup>&minus;&zeta;&omega;t</sup> (x<sub>0</sub> cos &omega;<sub>d</sub>t + (v<sub>0</sub> + \
             &zeta;&omega;x<sub>0</sub>) / &omega;<sub>d</sub> sin &omega;<sub>d</sub>t); a constant F shifts the \
             rest position to F/k.</li>\n</ul>",
            m = v.mass.name(),
            c = v.damping.name(),
            k = v.stiffness.name(),
            f = v.force.name(),
            x0 = v.x0.name(),
            v0 = v.v0.name(),
        )
    }

    fn example(_version: super::FmiVersion) -> String {
        let v = Self::vars();
        format!(
            "from fmpy import simulate_fmu\nres = simulate_fmu('Oscillator.fmu', stop_time=5.0, output_interval=1e-3,\n                   start_values={{'{k}': 400.0, '{c}': 1.0}}, output=['{x}', '{v}'])\nprint(res['{x}'][-1])",
            k = v.stiffness.name(),
            c = v.damping.name(),
            x = v.x.name(),
            v = v.v.name(),
        )
    }
}

impl CosimModel for Oscillator {
    crate::model_storage!();
    fn initialize(&mut self, _t0: f64) -> Result<(), CosimError> {
        let (v, x) = (self.vars, &self.values);
        self.state = Some([v.x0.get(x), v.v0.get(x)]);
        self.write_outputs();
        Ok(())
    }
    fn update_outputs(&mut self, _t: f64) {
        self.write_outputs();
    }
    fn do_step(&mut self, _t: f64, h: f64) -> Result<StepOutcome, CosimError> {
        let mut s = self
            .state
            .expect("do_step after initialize (the FMI state machine guarantees it)");
        let (m, c, k) = self.coefficients();
        let force = self.vars.force.get(&self.values);
        let longest = MAX_SUBSTEP.min(RATE_STEP / (c / m + (k / m).sqrt()));
        let n = (h / longest).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        let f = |s: [f64; 2]| [s[1], self.acceleration(s, force)];
        let add = |s: [f64; 2], d: [f64; 2], w: f64| [s[0] + w * d[0], s[1] + w * d[1]];
        for _ in 0..n {
            let k1 = f(s);
            let k2 = f(add(s, k1, dt / 2.0));
            let k3 = f(add(s, k2, dt / 2.0));
            let k4 = f(add(s, k3, dt));
            s = std::array::from_fn(|i| {
                s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        self.state = Some(s);
        self.write_outputs();
        Ok(StepOutcome::Completed)
    }
    fn save_internal(&self, w: &mut StateWriter) {
        match self.state {
            None => w.bool(false),
            Some(s) => {
                w.bool(true);
                w.f64s(&s);
            }
        }
    }
    fn load_internal(&mut self, r: &mut StateReader) -> Result<(), CosimError> {
        self.state = if r.bool()? {
            let s = r.f64s(2)?;
            Some([s[0], s[1]])
        } else {
            None
        };
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        0
    }
}
