//! A damped oscillator m·x'' + c·x' + k·x = F as a glue test model: one input, outputs,
//! fixed and tunable parameters of every base type, a way to fail a step (huge force →
//! non-finite state) and a way to panic inside `fmi2DoStep`.
#![allow(dead_code)]

use fmi_glue::{
    BaseUnit, DefaultExperiment, DisplayUnit, EnumItem, EnumerationType, InitContext, Model,
    ModelError, StepError, UnitDefinition, Variable,
};

#[derive(Debug, Clone)]
pub struct Oscillator {
    pub force: f64,
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub x_start: f64,
    pub substeps: i32,
    pub panic_in_step: bool,
    pub label: String,
    pub mode: i32,
    pub x: f64,
    pub v: f64,
    pub initialized: bool,
    pub steps_taken: i32,
}

impl Default for Oscillator {
    fn default() -> Self {
        Oscillator {
            force: 1.0,
            mass: 2.0,
            stiffness: 50.0,
            damping: 0.5,
            x_start: 0.1,
            substeps: 10,
            panic_in_step: false,
            label: "osc 100%".into(),
            mode: 1,
            x: 0.0,
            v: 0.0,
            initialized: false,
            steps_taken: 0,
        }
    }
}

pub static MODE: EnumerationType = EnumerationType {
    name: "Mode",
    description: "test enumeration",
    items: &[
        EnumItem {
            name: "plain",
            value: 1,
            description: "plain",
        },
        EnumItem {
            name: "fancy",
            value: 2,
            description: "fancy",
        },
    ],
};

pub mod vr {
    pub const FORCE: u32 = 0;
    pub const X: u32 = 1;
    pub const V: u32 = 2;
    pub const MASS: u32 = 3;
    pub const STIFFNESS: u32 = 4;
    pub const DAMPING: u32 = 5;
    pub const X_START: u32 = 6;
    pub const SUBSTEPS: u32 = 7;
    pub const PANIC: u32 = 8;
    pub const LABEL: u32 = 9;
    pub const MODE: u32 = 10;
    pub const STEPS: u32 = 11;
}

type V = Variable<Oscillator>;
static VARIABLES: [V; 12] = [
    V::real("F", "force", |m| m.force, Some(|m, x| m.force = x))
        .input()
        .unit("N"),
    V::real("x", "position", |m| m.x, None).output().unit("m"),
    V::real("v", "velocity", |m| m.v, None).output().unit("m/s"),
    V::real("m", "mass", |m| m.mass, Some(|m, x| m.mass = x))
        .parameter()
        .unit("kg")
        .min(0.0),
    V::real(
        "k",
        "stiffness",
        |m| m.stiffness,
        Some(|m, x| m.stiffness = x),
    )
    .tunable_parameter()
    .unit("N/m"),
    V::real("c", "damping", |m| m.damping, Some(|m, x| m.damping = x))
        .parameter()
        .unit("N.s/m"),
    V::real(
        "x_start",
        "x at t0",
        |m| m.x_start,
        Some(|m, x| m.x_start = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm"),
    V::integer(
        "substeps",
        "RK4 substeps per step",
        |m| m.substeps,
        Some(|m, x| m.substeps = x),
    )
    .parameter()
    .min(1.0)
    .max(1000.0),
    V::boolean(
        "panic",
        "panic inside doStep",
        |m| m.panic_in_step,
        Some(|m, x| m.panic_in_step = x),
    )
    .parameter(),
    V::string(
        "label",
        "free text",
        |m| &m.label,
        Some(|m, x| m.label = x.to_owned()),
    )
    .parameter(),
    V::enumeration(
        "mode",
        "an enumeration",
        &MODE,
        |m| m.mode,
        Some(|m, x| m.mode = x),
    )
    .parameter(),
    V::integer("steps", "steps taken", |m| m.steps_taken, None).output(),
];

impl Oscillator {
    fn accel(&self, x: f64, v: f64) -> f64 {
        (self.force - self.damping * v - self.stiffness * x) / self.mass
    }
}

impl Model for Oscillator {
    const MODEL_NAME: &'static str = "Oscillator";
    const MODEL_IDENTIFIER: &'static str = "Oscillator";
    const DESCRIPTION: &'static str = "damped oscillator (glue test model)";
    const VERSION: &'static str = "0.0.1";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 1e-3,
    };
    const UNITS: &'static [UnitDefinition] = &[
        UnitDefinition {
            name: "N",
            base: BaseUnit {
                kg: 1,
                m: 1,
                s: -2,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
            },
            display_units: &[],
        },
        UnitDefinition {
            name: "m",
            base: BaseUnit {
                kg: 0,
                m: 1,
                s: 0,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
            },
            display_units: &[DisplayUnit {
                name: "mm",
                factor: 1000.0,
                offset: 0.0,
            }],
        },
        UnitDefinition {
            name: "m/s",
            base: BaseUnit {
                kg: 0,
                m: 1,
                s: -1,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
            },
            display_units: &[],
        },
        UnitDefinition {
            name: "kg",
            base: BaseUnit {
                kg: 1,
                m: 0,
                s: 0,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
            },
            display_units: &[],
        },
        UnitDefinition {
            name: "N/m",
            base: BaseUnit {
                kg: 1,
                m: 0,
                s: -2,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
            },
            display_units: &[],
        },
        UnitDefinition {
            name: "N.s/m",
            base: BaseUnit {
                kg: 1,
                m: 0,
                s: -1,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
            },
            display_units: &[],
        },
    ];

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn exit_initialization(&mut self, _ctx: &InitContext<'_>) -> Result<(), ModelError> {
        if self.mass <= 0.0 {
            return Err(ModelError::new(format!(
                "parameter `m` = {} must be > 0",
                self.mass
            )));
        }
        self.x = self.x_start;
        self.v = 0.0;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), StepError> {
        if self.panic_in_step {
            panic!("deliberate test panic with 100% certainty");
        }
        let n = self.substeps.max(1);
        let h = step / f64::from(n);
        for _ in 0..n {
            let (x, v) = (self.x, self.v);
            let (k1x, k1v) = (v, self.accel(x, v));
            let (k2x, k2v) = (
                v + 0.5 * h * k1v,
                self.accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v),
            );
            let (k3x, k3v) = (
                v + 0.5 * h * k2v,
                self.accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v),
            );
            let (k4x, k4v) = (v + h * k3v, self.accel(x + h * k3x, v + h * k3v));
            self.x = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            self.v = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        self.steps_taken += 1;
        // Diverged far beyond anything physical counts as non-finite for this test model.
        if !(self.x.abs() < 1e100 && self.v.abs() < 1e100) {
            return Err(StepError::Discard(format!(
                "state diverged (x = {})",
                self.x
            )));
        }
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend([
            f64::from(u8::from(self.initialized)),
            self.x,
            self.v,
            f64::from(self.steps_taken),
        ]);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        let [init, x, v, steps] = state else {
            return Err(ModelError::new("oscillator state needs 4 numbers"));
        };
        self.initialized = *init != 0.0;
        self.x = *x;
        self.v = *v;
        self.steps_taken = *steps as i32;
        Ok(())
    }
}
