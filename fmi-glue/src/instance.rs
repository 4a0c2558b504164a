//! One FMU instance: the state machine, time, logging and snapshots around a [`Model`].
//! Everything here is safe Rust on plain slices; `capi` turns C pointers into those slices.

use std::ffi::{CStr, CString, c_char, c_int};
use std::path::PathBuf;

use crate::ffi::{CallbackFunctions, Status};
use crate::model::{InitContext, Model, StepError};
use crate::snapshot::{ModelIdentity, Snapshot, SnapshotError};
use crate::state::State;
use crate::variable::{Access, BaseType, Causality, Initial, Value, Variability, Variable};

/// The log categories every glue FMU declares, with their descriptions.
pub const LOG_CATEGORIES: [(&CStr, &str); 5] = [
    (
        c"logEvents",
        "Initialization, termination, resets and FMU-state calls",
    ),
    (c"logStatusWarning", "Warnings and discarded steps"),
    (
        c"logStatusError",
        "Errors (always logged, whatever the logging setting)",
    ),
    (
        c"logStatusFatal",
        "Fatal errors, e.g. internal panics (always logged)",
    ),
    (c"logAll", "All of the above"),
];

/// Index into [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Category {
    Events = 0,
    Warning = 1,
    Error = 2,
    Fatal = 3,
}
const LOG_ALL: usize = 4;

/// A failed call: the status to return and the message to log (allocated only on failure).
#[derive(Debug)]
pub(crate) struct Failure {
    pub status: Status,
    pub message: String,
}

pub(crate) fn fail(message: impl Into<String>) -> Failure {
    Failure {
        status: Status::Error,
        message: message.into(),
    }
}

pub(crate) type Res = Result<Status, Failure>;

/// Sends one message to a host logger: always the format `"%s"` with the message as the only
/// vararg, interior NULs replaced, so no text is ever interpreted as a format.
pub(crate) fn send_log(
    callbacks: &CallbackFunctions,
    instance_name: &CStr,
    status: Status,
    category: &CStr,
    message: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let text = CString::new(message.replace('\0', "\u{FFFD}")).unwrap_or_default();
    // SAFETY: the host promised a valid logger for the instance's lifetime; every pointer we
    // pass is a NUL-terminated string that outlives the call, and the format consumes exactly
    // one `char*` vararg.
    unsafe {
        logger(
            callbacks.component_environment,
            instance_name.as_ptr(),
            status.raw(),
            category.as_ptr(),
            c"%s".as_ptr(),
            text.as_ptr(),
        );
    }
}

/// The opaque object behind an `fmi2FMUstate` pointer.
pub(crate) struct FmuState {
    /// Sanity tag against pointers that are not ours (a weak check: we cannot validate a
    /// foreign pointer safely, but this catches stale or confused handles).
    tag: u64,
    pub bytes: Vec<u8>,
}

const FMU_STATE_TAG: u64 = 0x4649_4d32_5354_4154; // "FIM2STAT"

impl FmuState {
    pub fn new(bytes: Vec<u8>) -> Self {
        FmuState {
            tag: FMU_STATE_TAG,
            bytes,
        }
    }
    pub fn is_ours(&self) -> bool {
        self.tag == FMU_STATE_TAG
    }
}

/// One instance of model `M`.
pub struct Instance<M: Model> {
    pub(crate) name: CString,
    pub(crate) callbacks: CallbackFunctions,
    identity: ModelIdentity,
    logging_on_at_instantiate: bool,
    categories: [bool; 5],
    pub(crate) state: State,
    start_time: f64,
    time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    terminated: bool,
    last_step_status: Status,
    resource_dir: Option<PathBuf>,
    pub(crate) model: M,
    strings: Vec<CString>,
    /// Whether the model has seen a communication step since initialization (its
    /// [`Model::communication_step_warning`] is asked once, at the first step).
    step_seen: bool,
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(
        name: CString,
        callbacks: CallbackFunctions,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
    ) -> Self {
        Instance {
            name,
            callbacks,
            identity: ModelIdentity::of::<M>(),
            logging_on_at_instantiate: logging_on,
            categories: [logging_on; 5],
            state: State::Instantiated,
            start_time: 0.0,
            time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            terminated: false,
            last_step_status: Status::Ok,
            resource_dir,
            model: M::default(),
            strings: Vec::new(),
            step_seen: false,
        }
    }

    /// The model (for in-process inspection).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The state-machine state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The current communication point (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The decoded `fmuResourceLocation`, if the host gave a usable `file:` URI.
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }

    fn enabled(&self, category: Category) -> bool {
        self.categories[category as usize] || self.categories[LOG_ALL]
    }

    /// Logs `message` if its category is on; errors and fatal errors always go out.
    pub(crate) fn log(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok | Status::Pending => Category::Events,
            Status::Warning | Status::Discard => Category::Warning,
            Status::Error => Category::Error,
            Status::Fatal => Category::Fatal,
        };
        let always = matches!(status, Status::Discard | Status::Error | Status::Fatal);
        if always || self.enabled(category) {
            send_log(
                &self.callbacks,
                &self.name,
                status,
                LOG_CATEGORIES[category as usize].0,
                message,
            );
        }
    }

    /// Like `log` for `logEvents`, formatting only when the category is on.
    fn event(&self, f: impl FnOnce() -> String) {
        if self.enabled(Category::Events) {
            self.log(Status::Ok, &f());
        }
    }

    /// Moves to the state a failed call implies.
    pub(crate) fn after_failure(&mut self, status: Status) {
        match status {
            Status::Fatal => self.state = State::Fatal,
            Status::Error if self.state != State::Fatal => self.state = State::Error,
            _ => {}
        }
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Res {
        if categories.is_empty() {
            self.categories = [on; 5];
            return Ok(Status::Ok);
        }
        // Validate every name first so a rejected call changes nothing.
        for name in categories {
            if !LOG_CATEGORIES.iter().any(|(c, _)| c == name) {
                return Err(fail(format!(
                    "unknown log category `{}` (declared: logEvents, logStatusWarning, \
                     logStatusError, logStatusFatal, logAll)",
                    name.to_string_lossy()
                )));
            }
        }
        for name in categories {
            if let Some(i) = LOG_CATEGORIES.iter().position(|(c, _)| c == name) {
                self.categories[i] = on;
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Res {
        check_experiment(start, stop)?;
        self.start_time = start;
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        Ok(Status::Ok)
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> Res {
        self.state = State::InitializationMode;
        Ok(Status::Ok)
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> Res {
        let ctx = InitContext {
            start_time: self.start_time,
            resource_dir: self.resource_dir.as_deref(),
        };
        self.model
            .exit_initialization(&ctx)
            .map_err(|e| fail(e.message))?;
        self.state = State::StepComplete;
        self.step_seen = false;
        self.event(|| format!("initialized at t = {} s", self.time));
        Ok(Status::Ok)
    }

    pub(crate) fn terminate(&mut self) -> Res {
        self.state = State::Terminated;
        self.event(|| format!("terminated at t = {} s", self.time));
        Ok(Status::Ok)
    }

    pub(crate) fn reset(&mut self) -> Res {
        self.model = M::default();
        self.state = State::Instantiated;
        self.categories = [self.logging_on_at_instantiate; 5];
        self.start_time = 0.0;
        self.time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.terminated = false;
        self.last_step_status = Status::Ok;
        self.step_seen = false;
        self.event(|| "reset".to_owned());
        Ok(Status::Ok)
    }

    fn variable(&self, vr: u32, ty: BaseType) -> Result<&'static Variable<M>, Failure> {
        let Some(v) = M::variables().get(vr as usize) else {
            return Err(fail(format!(
                "unknown value reference {vr} (the model has {} variables)",
                M::variables().len()
            )));
        };
        if v.access.base_type() != ty {
            return Err(fail(format!(
                "variable `{}` (vr {vr}) is {}, not {}",
                v.name,
                v.access.element_name(),
                ty.name()
            )));
        }
        Ok(v)
    }

    /// The FMI rule for which variables may be set in the current state (FMI 2.0 §4.2.4, the
    /// co-simulation state table; inputs are also accepted in Instantiated because fmpy and the Compliance Checker set
    /// them there).
    fn check_settable(&self, vr: u32, v: &Variable<M>) -> Result<(), Failure> {
        let phase = match self.state {
            State::Instantiated => Phase::Instantiated,
            State::InitializationMode => Phase::Initialization,
            State::StepComplete => Phase::Step,
            _ => Phase::Other,
        };
        check_settable(phase, vr, v, self.state.name())
    }

    fn check_bounds(vr: u32, v: &Variable<M>, x: f64) -> Result<(), Failure> {
        check_bounds(vr, v, x)
    }

    pub(crate) fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Res {
        let mut status = Status::Ok;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = self.variable(*vr, BaseType::Real)?;
            if let Access::Real { get, .. } = v.access {
                *o = get(&self.model);
                if !o.is_finite() {
                    // A value the model derives from parameters may overflow before
                    // initialization refuses them: the host must not take it for a value.
                    // Sent whatever the debug-logging setting.
                    status = Status::Warning;
                    send_log(
                        &self.callbacks,
                        &self.name,
                        Status::Warning,
                        LOG_CATEGORIES[Category::Warning as usize].0,
                        &format!(
                            "fmi2GetReal: `{}` (vr {vr}) is {o}: it follows from parameters out \
                             of range, which initialization refuses",
                            v.name
                        ),
                    );
                }
            }
        }
        Ok(status)
    }

    pub(crate) fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Res {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            match self.variable(*vr, BaseType::Integer)?.access {
                Access::Integer { get, .. } | Access::Enumeration { get, .. } => {
                    *o = get(&self.model)
                }
                _ => {}
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_boolean(&self, vrs: &[u32], out: &mut [c_int]) -> Res {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Access::Boolean { get, .. } = self.variable(*vr, BaseType::Boolean)?.access {
                *o = c_int::from(get(&self.model));
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> Res {
        self.strings.clear();
        for vr in vrs {
            if let Access::String { get, .. } = self.variable(*vr, BaseType::String)?.access {
                let s = get(&self.model).replace('\0', "\u{FFFD}");
                self.strings.push(CString::new(s).unwrap_or_default());
            }
        }
        for (o, s) in out.iter_mut().zip(&self.strings) {
            *o = s.as_ptr();
        }
        Ok(Status::Ok)
    }

    /// Validates every element before applying any, so a rejected call changes nothing.
    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Res {
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.variable(*vr, BaseType::Real)?;
            self.check_settable(*vr, v)?;
            Self::check_bounds(*vr, v, *x)?;
        }
        for (vr, x) in vrs.iter().zip(values) {
            if let Access::Real { set: Some(set), .. } = M::variables()[*vr as usize].access {
                set(&mut self.model, *x);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Res {
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.variable(*vr, BaseType::Integer)?;
            self.check_settable(*vr, v)?;
            if let Access::Enumeration { ty, .. } = v.access {
                if !ty.contains(*x) {
                    return Err(fail(format!(
                        "value {x} for `{}` (vr {vr}) is not an item of {}",
                        v.name, ty.name
                    )));
                }
            } else {
                Self::check_bounds(*vr, v, f64::from(*x))?;
            }
        }
        for (vr, x) in vrs.iter().zip(values) {
            match M::variables()[*vr as usize].access {
                Access::Integer { set: Some(set), .. }
                | Access::Enumeration { set: Some(set), .. } => set(&mut self.model, *x),
                _ => {}
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[c_int]) -> Res {
        for vr in vrs {
            let v = self.variable(*vr, BaseType::Boolean)?;
            self.check_settable(*vr, v)?;
        }
        for (vr, x) in vrs.iter().zip(values) {
            if let Access::Boolean { set: Some(set), .. } = M::variables()[*vr as usize].access {
                set(&mut self.model, *x != 0);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Res {
        for vr in vrs {
            let v = self.variable(*vr, BaseType::String)?;
            self.check_settable(*vr, v)?;
        }
        for (vr, x) in vrs.iter().zip(values) {
            if let Access::String { set: Some(set), .. } = M::variables()[*vr as usize].access {
                set(&mut self.model, x);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn do_step(&mut self, tc: f64, h: f64) -> Res {
        check_step(self.time, self.stop_time, tc, h)?;
        if !self.step_seen {
            self.step_seen = true;
            if let Some(warning) = self.model.communication_step_warning(h) {
                // Sent whatever the debug-logging setting: it is about the user's set-up,
                // not a trace, and a user who has logging off is the one who needs it.
                send_log(
                    &self.callbacks,
                    &self.name,
                    Status::Warning,
                    LOG_CATEGORIES[Category::Warning as usize].0,
                    &format!("fmi2DoStep: {warning}"),
                );
            }
        }
        match self.model.do_step(tc, h) {
            Ok(()) => {
                self.time = tc + h;
                self.last_successful_time = self.time;
                self.last_step_status = Status::Ok;
                Ok(Status::Ok)
            }
            Err(StepError::Discard(msg)) => {
                self.state = State::StepFailed;
                self.terminated = true;
                self.last_step_status = Status::Discard;
                self.log(
                    Status::Discard,
                    &format!("fmi2DoStep: step from {tc} s discarded: {msg}"),
                );
                Ok(Status::Discard)
            }
            Err(StepError::Error(msg)) => Err(fail(msg)),
        }
    }

    pub(crate) fn status(&self, kind: c_int) -> Result<Status, Status> {
        if kind == crate::ffi::FMI2_DO_STEP_STATUS {
            Ok(self.last_step_status)
        } else {
            Err(Status::Discard)
        }
    }

    pub(crate) fn real_status(&self, kind: c_int) -> Result<f64, Status> {
        if kind == crate::ffi::FMI2_LAST_SUCCESSFUL_TIME {
            Ok(self.last_successful_time)
        } else {
            Err(Status::Discard)
        }
    }

    pub(crate) fn boolean_status(&self, kind: c_int) -> Result<bool, Status> {
        if kind == crate::ffi::FMI2_TERMINATED {
            Ok(self.terminated)
        } else {
            Err(Status::Discard)
        }
    }

    fn base_types() -> Vec<BaseType> {
        M::variables()
            .iter()
            .map(|v| v.access.base_type())
            .collect()
    }

    /// Encodes the complete instance state.
    pub(crate) fn snapshot(&self) -> Vec<u8> {
        let mut model_state = Vec::new();
        self.model.save_state(&mut model_state);
        Snapshot {
            state: self.state,
            terminated: self.terminated,
            start_time: self.start_time,
            time: self.time,
            stop_time: self.stop_time,
            last_successful_time: self.last_successful_time,
            values: M::variables()
                .iter()
                .map(|v| v.value(&self.model))
                .collect(),
            model_state,
        }
        .encode(&self.identity)
    }

    /// Checks a blob without applying it.
    pub(crate) fn decode(&self, bytes: &[u8]) -> Result<Snapshot, SnapshotError> {
        Snapshot::decode(bytes, &self.identity, &Self::base_types())
    }

    /// Restores a snapshot: settable variables through their setters, then the model's own
    /// state (which rebuilds tables if the parameters differ), then the state machine.
    pub(crate) fn restore(&mut self, bytes: &[u8]) -> Res {
        let snap = self.decode(bytes).map_err(|e| fail(e.to_string()))?;
        apply_values(&mut self.model, &snap.values)?;
        self.model
            .load_state(&snap.model_state)
            .map_err(|e| fail(format!("restoring the model state: {e}")))?;
        self.state = snap.state;
        self.terminated = snap.terminated;
        self.start_time = snap.start_time;
        self.time = snap.time;
        self.stop_time = snap.stop_time;
        self.last_successful_time = snap.last_successful_time;
        self.event(|| {
            format!(
                "FMU state restored: {} at t = {} s",
                self.state.name(),
                self.time
            )
        });
        Ok(Status::Ok)
    }
}

/// Which settable variables a state admits (the same rule in FMI 2.0 and FMI 3.0 for the
/// variables both standards share).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Phase {
    Instantiated,
    Initialization,
    Step,
    Other,
}

/// Whether `v` may be set in `phase` (FMI 2.0 §4.2.4; FMI 3.0 `docs/2_3_common_states.adoc`
/// agrees for non-structural variables); `state_name` names the state in the message.
pub(crate) fn check_settable<M>(
    phase: Phase,
    vr: u32,
    v: &Variable<M>,
    state_name: &str,
) -> Result<(), Failure> {
    if !v.access.is_settable() {
        return Err(fail(format!(
            "variable `{}` (vr {vr}) is not settable (causality {})",
            v.name,
            v.causality.as_str()
        )));
    }
    let input = v.causality == Causality::Input;
    let initial = v.effective_initial();
    let ok = match phase {
        Phase::Instantiated => {
            input
                || (v.variability != Variability::Constant
                    && matches!(initial, Some(Initial::Exact | Initial::Approx)))
        }
        Phase::Initialization => input || initial == Some(Initial::Exact),
        Phase::Step => {
            input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        Phase::Other => false,
    };
    if ok {
        Ok(())
    } else {
        Err(fail(format!(
            "variable `{}` (vr {vr}, {} {}) cannot be set in state {state_name}",
            v.name,
            v.variability.as_str(),
            v.causality.as_str(),
        )))
    }
}

/// Rejects a non-finite value or one outside the variable's min/max.
pub(crate) fn check_bounds<M>(vr: u32, v: &Variable<M>, x: f64) -> Result<(), Failure> {
    check_range(vr, v.name, v.min, v.max, x)
}

/// Rejects a non-finite `x` or one outside `min`/`max` for variable `name`.
pub(crate) fn check_range(
    vr: u32,
    name: &str,
    min: Option<f64>,
    max: Option<f64>,
    x: f64,
) -> Result<(), Failure> {
    if !x.is_finite() {
        return Err(fail(format!(
            "value {x} for `{name}` (vr {vr}) is not finite"
        )));
    }
    if let Some(min) = min
        && x < min
    {
        return Err(fail(format!(
            "value {x} for `{name}` (vr {vr}) is below its min {min}"
        )));
    }
    if let Some(max) = max
        && x > max
    {
        return Err(fail(format!(
            "value {x} for `{name}` (vr {vr}) is above its max {max}"
        )));
    }
    Ok(())
}

/// Restores a snapshot's variable values through the setters, after checking them all.
pub(crate) fn apply_values<M: Model>(model: &mut M, values: &[Value]) -> Result<(), Failure> {
    // The same checks as fmi2SetReal/Integer, all before anything is applied, so a forged
    // value is named as a set call would name it and a refused blob changes nothing.
    for (vr, (v, value)) in M::variables().iter().zip(values).enumerate() {
        let x = match (v.access, value) {
            (Access::Real { set: Some(_), .. }, Value::Real(x)) => *x,
            (Access::Integer { set: Some(_), .. }, Value::Integer(x)) => f64::from(*x),
            _ => continue,
        };
        check_bounds(vr as u32, v, x)
            .map_err(|f| fail(format!("serialized state: {}", f.message)))?;
    }
    for (v, value) in M::variables().iter().zip(values) {
        match (v.access, value) {
            (Access::Real { set: Some(set), .. }, Value::Real(x)) => set(model, *x),
            (Access::Integer { set: Some(set), .. }, Value::Integer(x)) => set(model, *x),
            (
                Access::Enumeration {
                    ty, set: Some(set), ..
                },
                Value::Integer(x),
            ) => {
                if !ty.contains(*x) {
                    return Err(fail(format!(
                        "serialized state holds {x} for `{}`, not an item of {}",
                        v.name, ty.name
                    )));
                }
                set(model, *x)
            }
            (Access::Boolean { set: Some(set), .. }, Value::Boolean(x)) => set(model, *x),
            (Access::String { set: Some(set), .. }, Value::String(x)) => set(model, x),
            _ => {}
        }
    }
    Ok(())
}

/// The checks every `DoStep` makes before the model runs: a finite positive step, from the
/// instance's time, not past a defined stop time.
pub(crate) fn check_step(
    time: f64,
    stop_time: Option<f64>,
    tc: f64,
    h: f64,
) -> Result<(), Failure> {
    if !(h.is_finite() && h > 0.0) {
        return Err(fail(format!(
            "communicationStepSize = {h} must be finite and > 0"
        )));
    }
    // fmpy computes tc = start + n·h while we store tc_prev + h_prev; the two differ by a
    // few ulps, so compare relative to the magnitudes involved.
    let tol = 1e-9 * time.abs().max(tc.abs()).max(h);
    if !tc.is_finite() || (tc - time).abs() > tol {
        return Err(fail(format!(
            "currentCommunicationPoint = {tc} s differs from the instance time {} s",
            time
        )));
    }
    if let Some(stop) = stop_time
        && tc + h > stop + 1e-9 * stop.abs().max(h)
    {
        return Err(fail(format!(
            "step to {} s would pass the stop time {stop} s",
            tc + h
        )));
    }
    Ok(())
}

/// A finite start time and, if defined, a finite stop time not before it.
pub(crate) fn check_experiment(start: f64, stop: Option<f64>) -> Result<(), Failure> {
    if !start.is_finite() {
        return Err(fail(format!("startTime = {start} is not finite")));
    }
    if let Some(stop) = stop
        && !(stop.is_finite() && stop >= start)
    {
        return Err(fail(format!(
            "stopTime = {stop} must be finite and not before startTime = {start}"
        )));
    }
    Ok(())
}
