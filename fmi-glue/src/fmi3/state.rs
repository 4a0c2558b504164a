//! The co-simulation state machine of FMI 3.0 (`docs/2_3_common_states.adoc` and
//! `docs/4_2_co-simulation_api.adoc`), as one bit mask of allowed states per function.
//!
//! Entered: Instantiated, Configuration Mode, Initialization Mode, Step Mode, Terminated, and
//! Fatal (a panic). Never entered because the glue declares neither `hasEventMode` nor tunable
//! structural parameters nor `providesIntermediateUpdate`: Event Mode, Reconfiguration Mode,
//! Intermediate Update Mode. A call that returns `fmi3Error` leaves the instance in Terminated
//! ("If any function called in super state FMU State Settable returns fmi3Error, the FMU
//! enters state Terminated"), unsupported functions included, from where Get, the FMU-state
//! functions, Reset and FreeInstance remain legal.

/// States of one FMI 3.0 instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State3 {
    /// After instantiate, `fmi3Reset` or `fmi3ExitConfigurationMode`.
    Instantiated = 0,
    /// Between `fmi3EnterConfigurationMode` and `fmi3ExitConfigurationMode`.
    ConfigurationMode = 1,
    /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
    InitializationMode = 2,
    /// At a communication point.
    StepMode = 3,
    /// After `fmi3Terminate` or a call that returned `fmi3Error`.
    Terminated = 4,
    /// A function returned `fmi3Fatal` (an internal panic); only FreeInstance is allowed.
    Fatal = 5,
}

impl State3 {
    /// All states, in code order.
    pub const ALL: [State3; 6] = [
        State3::Instantiated,
        State3::ConfigurationMode,
        State3::InitializationMode,
        State3::StepMode,
        State3::Terminated,
        State3::Fatal,
    ];

    /// Bit of this state in a mask.
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// The state with code `code` (snapshots store the code).
    pub fn from_code(code: u8) -> Option<State3> {
        State3::ALL.get(code as usize).copied()
    }

    /// Name for log messages, as the standard names the state.
    pub const fn name(self) -> &'static str {
        match self {
            State3::Instantiated => "Instantiated",
            State3::ConfigurationMode => "Configuration Mode",
            State3::InitializationMode => "Initialization Mode",
            State3::StepMode => "Step Mode",
            State3::Terminated => "Terminated",
            State3::Fatal => "Fatal",
        }
    }
}

const INST: u8 = State3::Instantiated.bit();
const CONF: u8 = State3::ConfigurationMode.bit();
const INIT: u8 = State3::InitializationMode.bit();
const STEP: u8 = State3::StepMode.bit();
const TERM: u8 = State3::Terminated.bit();
/// Every state after a successful instantiate but Fatal ("FMU State Settable").
const SETTABLE: u8 = INST | CONF | INIT | STEP | TERM;

/// Every implemented FMI 3.0 function that takes an instance, with its allowed-state mask.
/// (The unsupported ones refuse in every state and change nothing.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Function3 {
    SetDebugLogging,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    DoStep,
}

impl Function3 {
    /// Every function, for table-driven tests.
    pub const ALL: [Function3; 16] = {
        use Function3::*;
        [
            SetDebugLogging,
            EnterConfigurationMode,
            ExitConfigurationMode,
            EnterInitializationMode,
            ExitInitializationMode,
            Terminate,
            Reset,
            Get,
            Set,
            GetFmuState,
            SetFmuState,
            FreeFmuState,
            SerializedFmuStateSize,
            SerializeFmuState,
            DeserializeFmuState,
            DoStep,
        ]
    };

    /// States in which the call is legal. Get/Set are further restricted per variable.
    pub const fn allowed_mask(self) -> u8 {
        use Function3::*;
        match self {
            SetDebugLogging | Reset => SETTABLE,
            GetFmuState | SetFmuState | FreeFmuState => SETTABLE,
            SerializedFmuStateSize | SerializeFmuState | DeserializeFmuState => SETTABLE,
            // Step Mode would enter Reconfiguration Mode, which needs tunable structural
            // parameters; the glue refuses it there with that reason instead of "illegal".
            EnterConfigurationMode => INST | STEP,
            ExitConfigurationMode => CONF,
            EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => STEP,
            // Configuration Mode lists only Set (structural parameters) and
            // ExitConfigurationMode among the value functions (`2_3_common_states.adoc`).
            Get => INST | INIT | STEP | TERM,
            Set => INST | CONF | INIT | STEP,
            DoStep => STEP,
        }
    }

    /// Whether the call is legal in `state`.
    pub const fn allowed_in(self, state: State3) -> bool {
        self.allowed_mask() & state.bit() != 0
    }
}
