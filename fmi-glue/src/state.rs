//! The co-simulation state machine of FMI 2.0 (spec §4.2.4, "State Machine of Calling
//! Sequence from Master to Slave"), as one bit mask of allowed states per function.

/// States of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated = 0,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1,
    /// At a communication point.
    StepComplete = 2,
    /// Asynchronous step running (never entered: steps are synchronous).
    StepInProgress = 3,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed = 4,
    /// `fmi2CancelStep` succeeded (never entered).
    StepCanceled = 5,
    /// After `fmi2Terminate`.
    Terminated = 6,
    /// A function returned `fmi2Error`.
    Error = 7,
    /// A function returned `fmi2Fatal` (e.g. an internal panic); nothing is allowed.
    Fatal = 8,
}

impl State {
    /// All states, in code order.
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// Bit of this state in a mask.
    pub const fn bit(self) -> u16 {
        1 << self as u8
    }

    /// The state with code `code` (snapshots store the code).
    pub fn from_code(code: u8) -> Option<State> {
        State::ALL.get(code as usize).copied()
    }

    /// Name for log messages.
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }
}

const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const DONE: u16 = State::StepComplete.bit();
const PROG: u16 = State::StepInProgress.bit();
const FAIL: u16 = State::StepFailed.bit();
const CANC: u16 = State::StepCanceled.bit();
const TERM: u16 = State::Terminated.bit();
const ERR: u16 = State::Error.bit();

/// Every FMI function that takes a component, with its allowed-state mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// Every function, for table-driven tests.
    pub const ALL: [Function; 31] = {
        use Function::*;
        [
            SetDebugLogging,
            FreeInstance,
            SetupExperiment,
            EnterInitializationMode,
            ExitInitializationMode,
            Terminate,
            Reset,
            GetReal,
            GetInteger,
            GetBoolean,
            GetString,
            SetReal,
            SetInteger,
            SetBoolean,
            SetString,
            GetFmuState,
            SetFmuState,
            FreeFmuState,
            SerializedFmuStateSize,
            SerializeFmuState,
            DeSerializeFmuState,
            GetDirectionalDerivative,
            SetRealInputDerivatives,
            GetRealOutputDerivatives,
            DoStep,
            CancelStep,
            GetStatus,
            GetRealStatus,
            GetIntegerStatus,
            GetBooleanStatus,
            GetStringStatus,
        ]
    };

    /// The C function name.
    pub const fn name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFmuState => "fmi2GetFMUstate",
            SetFmuState => "fmi2SetFMUstate",
            FreeFmuState => "fmi2FreeFMUstate",
            SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            SerializeFmuState => "fmi2SerializeFMUstate",
            DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// States in which the spec allows the call (the ✓ and numbered cells of the table).
    pub const fn allowed_mask(self) -> u16 {
        use Function::*;
        match self {
            SetDebugLogging => INST | INIT | DONE | PROG | FAIL | CANC | TERM | ERR,
            FreeInstance | Reset => INST | INIT | DONE | FAIL | CANC | TERM | ERR,
            SetupExperiment | EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => DONE | FAIL,
            GetReal | GetInteger | GetBoolean | GetString => INIT | DONE | FAIL | CANC | TERM | ERR,
            SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
            GetFmuState
            | SetFmuState
            | FreeFmuState
            | SerializedFmuStateSize
            | SerializeFmuState
            | DeSerializeFmuState => INST | INIT | DONE | FAIL | CANC | TERM | ERR,
            GetDirectionalDerivative => INIT | DONE | FAIL | CANC | TERM | ERR,
            SetRealInputDerivatives => INST | INIT | DONE,
            GetRealOutputDerivatives => DONE | FAIL | CANC | TERM | ERR,
            DoStep => DONE,
            CancelStep => PROG,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                DONE | PROG | FAIL | TERM
            }
        }
    }

    /// Whether the call is legal in `state`.
    pub const fn allowed_in(self, state: State) -> bool {
        self.allowed_mask() & state.bit() != 0
    }
}
