//! One FMI 3.0 instance: the state machine, time, logging and snapshots around a
//! [`Fmi3Model`]. Safe Rust on plain slices; `fmi3::capi` turns C pointers into them.

use std::ffi::{CStr, CString, c_char, c_void};
use std::path::PathBuf;

use crate::ffi::Status;
use crate::fmi3::state::State3;
use crate::fmi3::variable::{Fmi3Model, Kind3, Var3, lookup};
use crate::hash::fnv1a_64;
use crate::instance::{
    Failure, LOG_CATEGORIES, Phase, Res, apply_values, check_bounds, check_experiment, check_range,
    check_settable, check_step, fail,
};
use crate::model::{InitContext, StepError};
use crate::snapshot::{ModelIdentity, Snapshot};
use crate::state::State;
use crate::variable::{Access, BaseType};

/// `fmi3LogMessageCallback`: not variadic, no instance name; the message is final text.
pub type LogMessage = unsafe extern "C" fn(*mut c_void, i32, *const c_char, *const c_char);

/// The C types of FMI 3.0 Get/Set functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Type3 {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Type3 {
    /// The type's name as in `fmi3Get<Name>`.
    pub const fn name(self) -> &'static str {
        match self {
            Type3::Float32 => "Float32",
            Type3::Float64 => "Float64",
            Type3::Int8 => "Int8",
            Type3::UInt8 => "UInt8",
            Type3::Int16 => "Int16",
            Type3::UInt16 => "UInt16",
            Type3::Int32 => "Int32",
            Type3::UInt32 => "UInt32",
            Type3::Int64 => "Int64",
            Type3::UInt64 => "UInt64",
            Type3::Boolean => "Boolean",
            Type3::String => "String",
            Type3::Binary => "Binary",
            Type3::Clock => "Clock",
        }
    }
}

/// The FMI 3.0 type through which a variable is accessed (an FMI 2.0 Enumeration is read and
/// written as Int64 in FMI 3.0).
pub fn type_of<M: Fmi3Model>(v: &Var3<M>) -> Type3 {
    match v {
        Var3::Common(v) => match v.access {
            Access::Real { .. } => Type3::Float64,
            Access::Integer { .. } => Type3::Int32,
            Access::Enumeration { .. } => Type3::Int64,
            Access::Boolean { .. } => Type3::Boolean,
            Access::String { .. } => Type3::String,
        },
        Var3::Extra(v) => match v.kind {
            Kind3::Independent | Kind3::StructuralFloat64 { .. } => Type3::Float64,
            Kind3::Float64ArrayOutput { .. } => Type3::Float64,
            Kind3::StructuralUInt64 { .. } => Type3::UInt64,
            Kind3::Int32Output { .. } => Type3::Int32,
        },
    }
}

const FMU_STATE_MAGIC: &[u8; 8] = b"FMI3SNAP";
const FMU_STATE_VERSION: u32 = 1;
/// Offset of the state-machine code in a serialized FMU state (after magic and version).
const FMU_STATE_STATE_OFFSET: usize = 12;

/// The state-machine state a serialized FMU state records, if `bytes` starts like one (the
/// checksum is not checked). Lets a host that sees only the C API (a test driving a shipped
/// binary) tell which state an instance is in: fmi3GetFMUState and fmi3SerializeFMUState are
/// legal in every state but Fatal and change nothing.
pub fn recorded_state(bytes: &[u8]) -> Option<State3> {
    if bytes.get(..8)? != FMU_STATE_MAGIC {
        return None;
    }
    State3::from_code(*bytes.get(FMU_STATE_STATE_OFFSET)?)
}

/// One instance of model `M` under FMI 3.0.
pub struct Instance3<M: Fmi3Model> {
    name: CString,
    environment: *mut c_void,
    log_message: Option<LogMessage>,
    identity: ModelIdentity,
    logging_on_at_instantiate: bool,
    categories: [bool; 5],
    pub(crate) state: State3,
    start_time: f64,
    time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    /// A step returned Discard; the next DoStep is refused until a state is restored or reset.
    discarded: bool,
    /// Whether this initialization has made its first step (the sampling advice is asked once).
    step_seen: bool,
    resource_dir: Option<PathBuf>,
    pub(crate) model: M,
    strings: Vec<CString>,
}

/// Sends one message to an FMI 3.0 logger, interior NULs replaced.
pub(crate) fn send_log3(
    log_message: Option<LogMessage>,
    environment: *mut c_void,
    status: Status,
    category: &CStr,
    message: &str,
) {
    let Some(logger) = log_message else {
        return;
    };
    let text = CString::new(message.replace('\0', "\u{FFFD}")).unwrap_or_default();
    // SAFETY: the host promised a valid callback for the instance's lifetime; both strings are
    // NUL-terminated and outlive the call.
    unsafe { logger(environment, status.raw(), category.as_ptr(), text.as_ptr()) }
}

fn category_of(status: Status) -> usize {
    match status {
        Status::Ok | Status::Pending => 0,
        Status::Warning | Status::Discard => 1,
        Status::Error => 2,
        Status::Fatal => 3,
    }
}

impl<M: Fmi3Model> Instance3<M> {
    pub(crate) fn new(
        name: CString,
        environment: *mut c_void,
        log_message: Option<LogMessage>,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
    ) -> Result<Self, Failure> {
        let mut model = M::default();
        model
            .configure()
            .map_err(|e| fail(format!("default structural parameters: {e}")))?;
        Ok(Instance3 {
            name,
            environment,
            log_message,
            identity: ModelIdentity::of::<M>(),
            logging_on_at_instantiate: logging_on,
            categories: [logging_on; 5],
            state: State3::Instantiated,
            start_time: 0.0,
            time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            discarded: false,
            step_seen: false,
            resource_dir,
            model,
            strings: Vec::new(),
        })
    }

    /// The model (for in-process inspection).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The state-machine state.
    pub fn state(&self) -> State3 {
        self.state
    }

    /// The current communication point (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The instance name given at instantiate.
    pub fn name(&self) -> &CStr {
        &self.name
    }

    /// Logs `message` if its category is on; discards, errors and fatal errors always go out.
    pub(crate) fn log(&self, status: Status, message: &str) {
        let category = category_of(status);
        let always = matches!(status, Status::Discard | Status::Error | Status::Fatal);
        if always || self.categories[category] || self.categories[LOG_CATEGORIES.len() - 1] {
            send_log3(
                self.log_message,
                self.environment,
                status,
                LOG_CATEGORIES[category].0,
                message,
            );
        }
    }

    /// Moves to the state a failed call implies: Error → Terminated, Fatal → Fatal.
    pub(crate) fn after_failure(&mut self, status: Status) {
        match status {
            Status::Fatal => self.state = State3::Fatal,
            Status::Error if self.state != State3::Fatal => self.state = State3::Terminated,
            _ => {}
        }
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Res {
        if categories.is_empty() {
            self.categories = [on; 5];
            return Ok(Status::Ok);
        }
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            let Some(i) = LOG_CATEGORIES.iter().position(|(c, _)| c == name) else {
                return Err(fail(format!(
                    "unknown log category `{}` (declared: logEvents, logStatusWarning, \
                     logStatusError, logStatusFatal, logAll)",
                    name.to_string_lossy()
                )));
            };
            indices.push(i);
        }
        for i in indices {
            self.categories[i] = on;
        }
        Ok(Status::Ok)
    }

    pub(crate) fn enter_configuration_mode(&mut self) -> Res {
        if self.state == State3::StepMode {
            return Err(fail(
                "Reconfiguration Mode is not available: the structural parameters are fixed \
                 (set them in Configuration Mode before initialization)",
            ));
        }
        self.state = State3::ConfigurationMode;
        Ok(Status::Ok)
    }

    pub(crate) fn exit_configuration_mode(&mut self) -> Res {
        self.model.configure().map_err(|e| fail(e.message))?;
        self.state = State3::Instantiated;
        Ok(Status::Ok)
    }

    pub(crate) fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Res {
        check_experiment(start, stop)?;
        self.start_time = start;
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        self.state = State3::InitializationMode;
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
        self.state = State3::StepMode;
        self.discarded = false;
        self.step_seen = false;
        Ok(Status::Ok)
    }

    pub(crate) fn terminate(&mut self) -> Res {
        self.state = State3::Terminated;
        Ok(Status::Ok)
    }

    pub(crate) fn reset(&mut self) -> Res {
        let mut model = M::default();
        model
            .configure()
            .map_err(|e| fail(format!("default structural parameters: {e}")))?;
        self.model = model;
        self.state = State3::Instantiated;
        self.categories = [self.logging_on_at_instantiate; 5];
        self.start_time = 0.0;
        self.time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.discarded = false;
        Ok(Status::Ok)
    }

    /// Looks every value reference up, checks its type and that together they hold exactly
    /// `n_values` values (arrays count their elements, in row-major order).
    fn resolve(&self, vrs: &[u32], ty: Type3, n_values: usize) -> Result<(), Failure> {
        let mut total = 0usize;
        for &vr in vrs {
            let Some(v) = lookup::<M>(vr) else {
                return Err(fail(format!(
                    "unknown value reference {vr} (the model has {} variables)",
                    M::variables().len() + M::fmi3_variables().len()
                )));
            };
            let actual = type_of(&v);
            if actual != ty {
                return Err(fail(format!(
                    "variable `{}` (vr {vr}) is {}, not {}",
                    v.name(),
                    actual.name(),
                    ty.name()
                )));
            }
            total += match v {
                Var3::Extra(e) => match e.kind {
                    Kind3::Float64ArrayOutput { get, .. } => get(&self.model).len(),
                    _ => 1,
                },
                Var3::Common(_) => 1,
            };
        }
        if total != n_values {
            return Err(fail(format!(
                "nValues = {n_values}, but the {} value reference(s) {vrs:?} hold {total} \
                 value(s)",
                vrs.len()
            )));
        }
        Ok(())
    }

    /// Refuses a type that no variable of this model has (`n == 0` is a no-op).
    pub(crate) fn no_such_type(&self, vrs: &[u32], ty: Type3, n_values: usize) -> Res {
        if vrs.is_empty() && n_values == 0 {
            return Ok(Status::Ok);
        }
        self.resolve(vrs, ty, n_values)?;
        Err(fail(format!("the model has no {} variables", ty.name())))
    }

    pub(crate) fn get_float64(&self, vrs: &[u32], out: &mut [f64]) -> Res {
        self.resolve(vrs, Type3::Float64, out.len())?;
        let mut i = 0;
        for &vr in vrs {
            let x = match lookup::<M>(vr) {
                Some(Var3::Common(v)) => match v.access {
                    Access::Real { get, .. } => get(&self.model),
                    _ => continue,
                },
                Some(Var3::Extra(v)) => match v.kind {
                    Kind3::Independent => self.time,
                    Kind3::StructuralFloat64 { get, .. } => get(&self.model),
                    Kind3::Float64ArrayOutput { get, .. } => {
                        let a = get(&self.model);
                        out[i..i + a.len()].copy_from_slice(a);
                        i += a.len();
                        continue;
                    }
                    _ => continue,
                },
                None => continue,
            };
            out[i] = x;
            i += 1;
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_int32(&self, vrs: &[u32], out: &mut [i32]) -> Res {
        self.resolve(vrs, Type3::Int32, out.len())?;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            match lookup::<M>(vr) {
                Some(Var3::Common(v)) => {
                    if let Access::Integer { get, .. } = v.access {
                        *o = get(&self.model);
                    }
                }
                Some(Var3::Extra(v)) => {
                    if let Kind3::Int32Output { get } = v.kind {
                        *o = get(&self.model);
                    }
                }
                None => {}
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_int64(&self, vrs: &[u32], out: &mut [i64]) -> Res {
        self.resolve(vrs, Type3::Int64, out.len())?;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::Enumeration { get, .. } = v.access
            {
                *o = i64::from(get(&self.model));
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_uint64(&self, vrs: &[u32], out: &mut [u64]) -> Res {
        self.resolve(vrs, Type3::UInt64, out.len())?;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(Var3::Extra(v)) = lookup::<M>(vr)
                && let Kind3::StructuralUInt64 { get, .. } = v.kind
            {
                *o = get(&self.model);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_boolean(&self, vrs: &[u32], out: &mut [bool]) -> Res {
        self.resolve(vrs, Type3::Boolean, out.len())?;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::Boolean { get, .. } = v.access
            {
                *o = get(&self.model);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> Res {
        self.resolve(vrs, Type3::String, out.len())?;
        self.strings.clear();
        for &vr in vrs {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::String { get, .. } = v.access
            {
                let s = get(&self.model).replace('\0', "\u{FFFD}");
                self.strings.push(CString::new(s).unwrap_or_default());
            }
        }
        for (o, s) in out.iter_mut().zip(&self.strings) {
            *o = s.as_ptr();
        }
        Ok(Status::Ok)
    }

    fn phase(&self) -> Phase {
        match self.state {
            State3::Instantiated => Phase::Instantiated,
            State3::InitializationMode => Phase::Initialization,
            State3::StepMode => Phase::Step,
            _ => Phase::Other,
        }
    }

    /// The checks for setting one variable of the FMI 2.0 table in the current state.
    fn check_common(&self, vr: u32, v: &crate::variable::Variable<M>) -> Result<(), Failure> {
        check_settable(self.phase(), vr, v, self.state.name())
    }

    /// The checks for setting an FMI 3.0-only variable: structural parameters in
    /// Configuration Mode only, within their bounds.
    fn check_extra(
        &self,
        vr: u32,
        v: &crate::fmi3::variable::Variable3<M>,
        x: f64,
    ) -> Result<(), Failure> {
        if !v.is_structural() {
            return Err(fail(format!(
                "variable `{}` (vr {vr}) is not settable",
                v.name
            )));
        }
        if self.state != State3::ConfigurationMode {
            return Err(fail(format!(
                "structural parameter `{}` (vr {vr}) can only be set in Configuration Mode \
                 (the instance is in {}; call fmi3EnterConfigurationMode first)",
                v.name,
                self.state.name()
            )));
        }
        check_range(vr, v.name, v.min, v.max, x)
    }

    /// Validates every value before applying any, so a rejected call changes nothing.
    pub(crate) fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Res {
        self.resolve(vrs, Type3::Float64, values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            match lookup::<M>(vr) {
                Some(Var3::Common(v)) => {
                    self.check_common(vr, v)?;
                    check_bounds(vr, v, x)?;
                }
                Some(Var3::Extra(v)) => {
                    if matches!(v.kind, Kind3::Independent) {
                        return Err(fail(format!(
                            "`{}` (vr {vr}) is the independent variable and cannot be set",
                            v.name
                        )));
                    }
                    self.check_extra(vr, v, x)?;
                }
                None => {}
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            match lookup::<M>(vr) {
                Some(Var3::Common(v)) => {
                    if let Access::Real { set: Some(set), .. } = v.access {
                        set(&mut self.model, x);
                    }
                }
                Some(Var3::Extra(v)) => {
                    if let Kind3::StructuralFloat64 { set, .. } = v.kind {
                        set(&mut self.model, x);
                    }
                }
                None => {}
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_int32(&mut self, vrs: &[u32], values: &[i32]) -> Res {
        self.resolve(vrs, Type3::Int32, values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            match lookup::<M>(vr) {
                Some(Var3::Common(v)) => {
                    self.check_common(vr, v)?;
                    check_bounds(vr, v, f64::from(x))?;
                }
                Some(Var3::Extra(v)) => self.check_extra(vr, v, f64::from(x))?,
                None => {}
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::Integer { set: Some(set), .. } = v.access
            {
                set(&mut self.model, x);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_int64(&mut self, vrs: &[u32], values: &[i64]) -> Res {
        self.resolve(vrs, Type3::Int64, values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr) {
                self.check_common(vr, v)?;
                if let Access::Enumeration { ty, .. } = v.access
                    && !i32::try_from(x).is_ok_and(|x| ty.contains(x))
                {
                    return Err(fail(format!(
                        "value {x} for `{}` (vr {vr}) is not an item of {}",
                        v.name, ty.name
                    )));
                }
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::Enumeration { set: Some(set), .. } = v.access
                && let Ok(x) = i32::try_from(x)
            {
                set(&mut self.model, x);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_uint64(&mut self, vrs: &[u32], values: &[u64]) -> Res {
        self.resolve(vrs, Type3::UInt64, values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(Var3::Extra(v)) = lookup::<M>(vr) {
                // u64 → f64 rounds above 2^53, far beyond any bound a model declares.
                self.check_extra(vr, v, x as f64)?;
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(Var3::Extra(v)) = lookup::<M>(vr)
                && let Kind3::StructuralUInt64 { set, .. } = v.kind
            {
                set(&mut self.model, x);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[u8]) -> Res {
        self.resolve(vrs, Type3::Boolean, values.len())?;
        for &vr in vrs {
            if let Some(Var3::Common(v)) = lookup::<M>(vr) {
                self.check_common(vr, v)?;
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::Boolean { set: Some(set), .. } = v.access
            {
                set(&mut self.model, x != 0);
            }
        }
        Ok(Status::Ok)
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Res {
        self.resolve(vrs, Type3::String, values.len())?;
        for &vr in vrs {
            if let Some(Var3::Common(v)) = lookup::<M>(vr) {
                self.check_common(vr, v)?;
            }
        }
        for (&vr, x) in vrs.iter().zip(values) {
            if let Some(Var3::Common(v)) = lookup::<M>(vr)
                && let Access::String { set: Some(set), .. } = v.access
            {
                set(&mut self.model, x);
            }
        }
        Ok(Status::Ok)
    }

    /// `fmi3DoStep`: the status, whether the master should stop, and `lastSuccessfulTime`.
    pub(crate) fn do_step(&mut self, tc: f64, h: f64) -> Result<(Status, bool, f64), Failure> {
        if self.discarded {
            return Err(fail(format!(
                "the step from {} s was discarded; restore an FMU state or reset first",
                self.time
            )));
        }
        check_step(self.time, self.stop_time, tc, h)?;
        if !self.step_seen {
            self.step_seen = true;
            if let Some(warning) = self.model.communication_step_warning_fmi3(h) {
                // Sent whatever the debug-logging setting, as under FMI 2.0: it is about the
                // user's set-up, and a user with logging off is the one who needs it.
                send_log3(
                    self.log_message,
                    self.environment,
                    Status::Warning,
                    LOG_CATEGORIES[category_of(Status::Warning)].0,
                    &format!("fmi3DoStep: {warning}"),
                );
            }
        }
        match self.model.do_step_fmi3(tc, h) {
            Ok(()) => {
                self.time = tc + h;
                self.last_successful_time = self.time;
                Ok((Status::Ok, false, self.time))
            }
            Err(StepError::Discard(msg)) => {
                self.discarded = true;
                self.log(
                    Status::Discard,
                    &format!("fmi3DoStep: step from {tc} s discarded: {msg}"),
                );
                Ok((Status::Discard, true, self.last_successful_time))
            }
            Err(StepError::Error(msg)) => Err(fail(msg)),
        }
    }

    fn base_types() -> Vec<BaseType> {
        M::variables()
            .iter()
            .map(|v| v.access.base_type())
            .collect()
    }

    /// Encodes the complete instance state: an FMI3SNAP header (FMI 3.0 state, the model's
    /// FMI 3.0-only state) around the FMI 2.0 snapshot of the shared variables and dynamics,
    /// then a checksum over everything.
    pub(crate) fn snapshot(&self) -> Vec<u8> {
        let mut model_state = Vec::new();
        self.model.save_state(&mut model_state);
        let inner = Snapshot {
            state: State::Instantiated,
            terminated: self.discarded,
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
        .encode(&self.identity);
        let mut extra = Vec::new();
        self.model.save_state_fmi3(&mut extra);
        let mut b = Vec::with_capacity(32 + 8 * extra.len() + inner.len());
        b.extend_from_slice(FMU_STATE_MAGIC);
        b.extend_from_slice(&FMU_STATE_VERSION.to_le_bytes());
        b.push(self.state as u8);
        b.extend_from_slice(&(extra.len() as u64).to_le_bytes());
        for x in &extra {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&inner);
        let sum = fnv1a_64(&b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Checks a blob without applying it: (state, FMI 3.0-only model state, FMI 2.0 part).
    pub(crate) fn decode(&self, bytes: &[u8]) -> Result<(State3, Vec<f64>, Snapshot), Failure> {
        let bad = |why: &str| fail(format!("serialized FMI 3.0 state: {why}"));
        let header = 8 + 4 + 1 + 8;
        if bytes.len() < header + 8 {
            return Err(bad(&format!("truncated ({} bytes)", bytes.len())));
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        if fnv1a_64(body).to_le_bytes() != sum {
            return Err(bad("checksum mismatch"));
        }
        if &body[..8] != FMU_STATE_MAGIC {
            return Err(bad("no FMI3SNAP magic number"));
        }
        let version = u32::from_le_bytes([body[8], body[9], body[10], body[11]]);
        if version != FMU_STATE_VERSION {
            return Err(bad(&format!(
                "format version {version}, this binary reads {FMU_STATE_VERSION}"
            )));
        }
        let code = body[FMU_STATE_STATE_OFFSET];
        let state = State3::from_code(code)
            .filter(|s| *s != State3::Fatal)
            .ok_or_else(|| bad(&format!("unknown state code {code}")))?;
        let mut n = [0u8; 8];
        n.copy_from_slice(&body[13..21]);
        let n = usize::try_from(u64::from_le_bytes(n)).unwrap_or(usize::MAX);
        let extra_len = n
            .checked_mul(8)
            .filter(|len| *len <= body.len() - header)
            .ok_or_else(|| bad(&format!("{n} FMI 3.0 values do not fit")))?;
        let extra = body[header..header + extra_len]
            .chunks_exact(8)
            .map(|c| {
                let mut a = [0u8; 8];
                a.copy_from_slice(c);
                f64::from_le_bytes(a)
            })
            .collect();
        let inner = Snapshot::decode(
            &body[header + extra_len..],
            &self.identity,
            &Self::base_types(),
        )
        .map_err(|e| fail(e.to_string()))?;
        Ok((state, extra, inner))
    }

    /// Restores a snapshot: shared variables, the model's state, its FMI 3.0-only state, then
    /// the state machine. A refused blob may leave the model half restored, so the failure
    /// moves the instance to Terminated like any error (a reset or another restore recovers).
    pub(crate) fn restore(&mut self, bytes: &[u8]) -> Res {
        let (state, extra, snap) = self.decode(bytes)?;
        apply_values(&mut self.model, &snap.values)?;
        self.model
            .load_state(&snap.model_state)
            .map_err(|e| fail(format!("restoring the model state: {e}")))?;
        self.model
            .load_state_fmi3(&extra)
            .map_err(|e| fail(format!("restoring the FMI 3.0 model state: {e}")))?;
        self.state = state;
        self.discarded = snap.terminated;
        self.start_time = snap.start_time;
        self.time = snap.time;
        self.stop_time = snap.stop_time;
        self.last_successful_time = snap.last_successful_time;
        Ok(Status::Ok)
    }
}
