//! Call-sequence fuzzing of the gear FMU through its exported `fmi2*` symbols (in-process, the
//! rlib's `extern "C"` functions): long seeded random sequences of all 34 functions with
//! hostile arguments (NULL pointers wherever a host could pass one, NULL arrays with n > 0,
//! unknown value references, n up to the variable count + 10, NaN/±inf/huge/negative values,
//! zero and negative steps, wrong communication points, foreign and corrupted FMU states) in
//! every reachable state.
//!
//! Asserted for every call: the status is one of OK/Warning/Discard/Error (never Fatal, the
//! guard's answer to a caught panic, and nothing panics at all: a panic hook counts); every
//! Warning/Error (and every discarded step) reached the logger, always as `"%s"` with a declared
//! category; outputs read with OK are finite; the instance never enters the fatal state. After
//! each episode `fmi2Reset` must return OK and a default initialization and step must work,
//! then `fmi2FreeInstance` releases it.
//!
//! `ROBUSTNESS_SEED=<u64>` replays one seed; `ROBUSTNESS_CALLS=<n>` changes the calls per seed.

#[path = "shipped/mod.rs"]
mod shipped;
#[path = "../fmi-glue/tests/support/mod.rs"]
mod support;

use std::ffi::{CStr, CString, c_char, c_int};
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi_glue::{Access, BaseType, CallbackFunctions, Model, State, guid};
use pitted_gear_pair::fmu::{GearFmu, real_outputs, vr};
use support::host::{self, Api, C, LogSink, OK};

const WARNING: c_int = 1;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

fn api() -> Api {
    shipped::api_or_shipped(api_in_process!(pitted_gear_pair::fmu))
}

/// SplitMix64: small, seedable, good enough to drive a fuzzer.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

const N_VARS: usize = 56;

/// A hostile real: special values, extremes, or a plausible value near `typical`.
fn real(rng: &mut Rng, typical: f64) -> f64 {
    match rng.below(10) {
        0 => rng.pick(&[
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
        ]),
        1 => rng.pick(&[
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
            1e300,
            -1e300,
            1e20,
            -1.0,
        ]),
        2 => (rng.unit() - 0.5) * 10f64.powi(rng.below(40) as i32 - 20),
        3 => -typical,
        _ => typical * (0.8 + 0.4 * rng.unit()),
    }
}

fn integer(rng: &mut Rng) -> c_int {
    match rng.below(6) {
        0 => rng.pick(&[i32::MIN, i32::MAX, -1, 0, 1, 4, 10_001, 1 << 20]),
        1 => rng.next() as i32,
        2 => rng.below(4) as c_int,         // pitting.level items
        3 => 2 + 2 * rng.below(4) as c_int, // sensor.order
        _ => 12 + rng.below(50) as c_int,   // tooth numbers
    }
}

/// Value references: mostly valid, some unknown (the table has N_VARS).
fn value_reference(rng: &mut Rng) -> u32 {
    match rng.below(10) {
        0 => rng.pick(&[N_VARS as u32, N_VARS as u32 + 1, u32::MAX, 1 << 31]),
        1 => (N_VARS + rng.below(10)) as u32,
        _ => rng.below(N_VARS) as u32,
    }
}

/// An array length up to the variable count + 10.
fn count(rng: &mut Rng) -> usize {
    if rng.chance(0.5) {
        rng.below(3)
    } else {
        rng.below(N_VARS + 11)
    }
}

const STRINGS: [&[u8]; 12] = [
    b"",
    b"   ",
    b"1.9,5,0.3,0.2,0.4",
    b"1.9,5,0.3,0.2,0.4; 2.6,12,0.3,0.2,0.3",
    b"1.9,5,0.3,0.2,9",
    b"nan,nan,nan,nan,nan",
    b"1e308,1e308,1e308,1e308,1e308",
    b"-1,-1,-1,-1,-1",
    b"1.9,5,0.3",
    b"%s%s%n%x ;;;,,,",
    b"\xff\xfe\xfd not utf-8",
    b"1.9,5,0.3,0.2,0.4;",
];

/// The categories hosts pass to fmi2SetDebugLogging, declared or not.
const CATEGORIES: [&CStr; 7] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusError",
    c"logStatusFatal",
    c"logAll",
    c"logNonsense",
    c"",
];

static PANICS: AtomicUsize = AtomicUsize::new(0);

/// One instance in the pool, with its own log sink (the logger's environment pointer).
struct Inst {
    c: C,
    sink: Box<LogSink>,
    has_logger: bool,
    /// The communication point the instance should be at, as far as the fuzzer knows.
    time: f64,
}

#[derive(Default)]
struct Tally {
    calls: u64,
    by_status: [u64; 4],
    by_function: std::collections::BTreeMap<&'static str, u64>,
    states: [u64; 9],
    steps_ok: u64,
    steps_discarded: u64,
    initializations_ok: u64,
    recoveries: u64,
    slowest: std::collections::BTreeMap<&'static str, std::time::Duration>,
}

struct Fuzzer {
    api: Api,
    rng: Rng,
    guid: CString,
    typical: Vec<f64>,
    pool: Vec<Inst>,
    handles: Vec<C>,
    blobs: Vec<Vec<u8>>,
    tally: Tally,
    seed: u64,
    /// This call's arguments are hostile (else plausible, to walk deep into the state machine).
    hostile: bool,
    /// When the current call began (for the slowest-call report).
    started: std::time::Instant,
    /// Settable variables of each base type (Real, Integer incl. enumerations, String).
    settable: [Vec<u32>; 3],
}

impl Fuzzer {
    fn new(seed: u64) -> Self {
        let d = GearFmu::default();
        let typical = GearFmu::variables()
            .iter()
            .map(|v| match v.access {
                Access::Real { get, .. } => {
                    let x = get(&d);
                    if x == 0.0 { 1e-3 } else { x }
                }
                _ => 1.0,
            })
            .collect();
        Fuzzer {
            api: api(),
            rng: Rng(seed),
            guid: CString::new(guid::<GearFmu>()).unwrap(),
            typical,
            pool: Vec::new(),
            handles: Vec::new(),
            blobs: Vec::new(),
            tally: Tally::default(),
            seed,
            hostile: true,
            started: std::time::Instant::now(),
            settable: [BaseType::Real, BaseType::Integer, BaseType::String].map(|t| {
                (0..N_VARS as u32)
                    .filter(|&r| {
                        let a = &GearFmu::variables()[r as usize].access;
                        a.is_settable() && a.base_type() == t
                    })
                    .collect()
            }),
        }
    }

    /// A plausible next function for an instance in `state` (indices as in `one_call`; 100 is
    /// "set an absurd torque", the way to a discarded step).
    fn guided(&mut self, state: State) -> usize {
        let choices: &[usize] = match state {
            State::Instantiated => &[5, 5, 6, 6, 14, 15, 17, 18, 10],
            State::InitializationMode => &[7, 7, 7, 14, 15, 17, 10, 11, 18],
            State::StepComplete => &[
                27, 27, 27, 27, 27, 27, 27, 27, 10, 10, 11, 14, 14, 18, 19, 22, 23, 8, 9, 29, 30,
                32, 100,
            ],
            State::StepFailed => &[29, 30, 32, 10, 8, 9, 19, 18],
            State::Terminated => &[10, 9, 19, 18, 22, 29],
            _ => &[9, 9, 9, 10, 19, 18, 23],
        };
        self.rng.pick(choices)
    }

    fn fail(&self, call: &str, why: &str, inst: Option<&Inst>) -> ! {
        let log = inst.map(|i| i.sink.take()).unwrap_or_default();
        panic!(
            "seed {} call #{} {call}: {why}\nlast log lines: {:#?}",
            self.seed,
            self.tally.calls,
            log.iter().rev().take(5).collect::<Vec<_>>()
        );
    }

    /// Checks one returned status and the log lines the call produced.
    fn check(&mut self, name: &'static str, status: c_int, k: Option<usize>) {
        let spent = self.started.elapsed();
        let slot = self.tally.slowest.entry(name).or_default();
        *slot = (*slot).max(spent);
        self.tally.calls += 1;
        *self.tally.by_function.entry(name).or_default() += 1;
        if !(0..=3).contains(&status) {
            let inst = k.map(|k| &self.pool[k]);
            self.fail(name, &format!("illegal status {status}"), inst);
        }
        self.tally.by_status[status as usize] += 1;
        let Some(k) = k else { return };
        let inst = &self.pool[k];
        let lines = inst.sink.take();
        for l in &lines {
            if l.format != "%s"
                || !CATEGORIES[..5]
                    .iter()
                    .any(|c| c.to_str() == Ok(&l.category))
            {
                self.fail(name, &format!("bad log line {l:?}"), Some(inst));
            }
            if l.status == 4 || l.message.contains("panic") {
                self.fail(name, &format!("fatal log {l:?}"), Some(inst));
            }
        }
        let must_log =
            status == ERROR || status == WARNING || (status == DISCARD && name == "fmi2DoStep");
        if must_log && inst.has_logger && !lines.iter().any(|l| l.status == status) {
            self.fail(name, "non-OK status without a log message", Some(inst));
        }
        let state = unsafe { fmi_glue::capi::state_of::<GearFmu>(inst.c) };
        if state == State::Fatal {
            self.fail(name, "instance went fatal", Some(inst));
        }
        self.tally.states[state as usize] += 1;
    }

    /// A live instance (index into the pool) or NULL (None).
    fn target(&mut self) -> Option<usize> {
        if self.pool.is_empty() || self.rng.chance(0.04) {
            None
        } else {
            Some(self.rng.below(self.pool.len()))
        }
    }

    fn c(&self, k: Option<usize>) -> C {
        k.map_or(std::ptr::null_mut(), |k| self.pool[k].c)
    }

    fn instantiate(&mut self) {
        let sink = Box::new(LogSink::default());
        let mut cb = host::callbacks(&sink);
        let has_logger = !self.rng.chance(0.1);
        if !has_logger {
            cb.logger = None;
        }
        let wrong_guid = c"{00000000-0000-0000-0000-000000000000}";
        let names: [*const c_char; 4] = [
            c"fuzz".as_ptr(),
            c"fuzz".as_ptr(),
            c"".as_ptr(),
            std::ptr::null(),
        ];
        let guids: [*const c_char; 4] = [
            self.guid.as_ptr(),
            self.guid.as_ptr(),
            wrong_guid.as_ptr(),
            std::ptr::null(),
        ];
        let resources: [*const c_char; 5] = [
            c"file:///tmp/some%20dir/resources".as_ptr(),
            c"file:/tmp/r".as_ptr(),
            c"http://example.invalid/%zz".as_ptr(),
            c"file://otherhost/x".as_ptr(),
            std::ptr::null(),
        ];
        let name = if self.rng.chance(0.9) {
            names[0]
        } else {
            self.rng.pick(&names)
        };
        let g = if self.rng.chance(0.9) {
            guids[0]
        } else {
            self.rng.pick(&guids)
        };
        let fmu_type = if self.rng.chance(0.9) {
            1
        } else {
            self.rng.pick(&[0, 2, -1])
        };
        let functions: *const CallbackFunctions = if self.rng.chance(0.03) {
            std::ptr::null()
        } else {
            &cb
        };
        let c = unsafe {
            (self.api.instantiate)(
                name,
                fmu_type,
                g,
                self.rng.pick(&resources),
                functions,
                self.rng.below(2) as c_int,
                self.rng.below(2) as c_int,
            )
        };
        self.tally.calls += 1;
        *self.tally.by_function.entry("fmi2Instantiate").or_default() += 1;
        let valid = name == names[0] && g == guids[0] && fmu_type == 1 && !functions.is_null();
        if c.is_null() {
            self.tally.by_status[ERROR as usize] += 1;
            if valid {
                self.fail("fmi2Instantiate", "refused valid arguments", None);
            }
            if has_logger && !functions.is_null() && sink.take().is_empty() {
                self.fail("fmi2Instantiate", "NULL without a log message", None);
            }
            return;
        }
        self.tally.by_status[OK as usize] += 1;
        if !valid {
            self.fail("fmi2Instantiate", "accepted invalid arguments", None);
        }
        if self.pool.len() >= 3 {
            let k = self.rng.below(self.pool.len());
            self.free_instance(k);
        }
        self.pool.push(Inst {
            c,
            sink,
            has_logger,
            time: 0.0,
        });
    }

    /// Recovery check, then fmi2FreeInstance: Reset must work from whatever state the fuzzing
    /// left, and the reset instance must initialize and step like a fresh one.
    fn free_instance(&mut self, k: usize) {
        let c = self.pool[k].c;
        let a = self.api;
        let status = unsafe { (a.reset)(c) };
        self.check("fmi2Reset", status, Some(k));
        if status != OK {
            self.fail(
                "fmi2Reset",
                "reset after fuzzing failed",
                Some(&self.pool[k]),
            );
        }
        unsafe {
            let steps = [
                (a.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                (a.enter_initialization_mode)(c),
                (a.exit_initialization_mode)(c),
                (a.do_step)(c, 0.0, 1e-4, 1),
            ];
            for (s, name) in steps.iter().zip([
                "fmi2SetupExperiment",
                "fmi2EnterInitializationMode",
                "fmi2ExitInitializationMode",
                "fmi2DoStep",
            ]) {
                self.check(name, *s, Some(k));
                if *s != OK {
                    self.fail(
                        name,
                        "default life cycle after reset failed",
                        Some(&self.pool[k]),
                    );
                }
            }
            let mut w = f64::NAN;
            let s = (a.get_real)(c, &vr("pinion.w"), 1, &mut w);
            self.check("fmi2GetReal", s, Some(k));
            if s != OK || !(w > 150.0 && w < 230.0) {
                self.fail("fmi2GetReal", &format!("pinion.w {w} after reset"), None);
            }
        }
        self.tally.recoveries += 1;
        let inst = self.pool.swap_remove(k);
        unsafe { (a.free_instance)(inst.c) };
        self.tally.calls += 1;
        *self
            .tally
            .by_function
            .entry("fmi2FreeInstance")
            .or_default() += 1;
        self.tally.by_status[OK as usize] += 1;
    }

    /// A value-reference array of length n (or NULL when `null`), kept alive by the caller.
    fn vrs(&mut self, n: usize) -> Vec<u32> {
        (0..n).map(|_| value_reference(&mut self.rng)).collect()
    }

    /// Value references for a getter or setter of base type `ty` (index into `settable`):
    /// hostile ones, or settable variables of the right type (inputs only in stepComplete).
    fn typed_vrs(&mut self, ty: usize, state: State) -> Vec<u32> {
        if self.hostile {
            let n = count(&mut self.rng);
            return self.vrs(n);
        }
        let n = 1 + self.rng.below(3);
        (0..n)
            .map(|_| {
                if state == State::StepComplete && ty == 0 {
                    self.rng
                        .pick(&[vr("pinion.tau"), vr("gear.tau"), vr("mesh.damping_ratio")])
                } else {
                    let list = &self.settable[ty];
                    list[self.rng.below(list.len())]
                }
            })
            .collect()
    }

    fn maybe_null<T>(&mut self, v: &mut [T]) -> *mut T {
        if self.hostile && self.rng.chance(0.06) {
            std::ptr::null_mut()
        } else {
            v.as_mut_ptr()
        }
    }

    fn real_for(&mut self, r: u32) -> f64 {
        let t = self.typical.get(r as usize).copied().unwrap_or(1.0);
        if self.hostile {
            real(&mut self.rng, t)
        } else {
            t * (0.95 + 0.1 * self.rng.unit())
        }
    }

    fn one_call(&mut self) {
        self.started = std::time::Instant::now();
        if self.pool.is_empty() || self.rng.chance(0.002) {
            self.instantiate();
            return;
        }
        let a = self.api;
        let k = self.target();
        let c = self.c(k);
        let state = k.map_or(State::Error, |k| unsafe {
            fmi_glue::capi::state_of::<GearFmu>(self.pool[k].c)
        });
        self.hostile = k.is_none() || self.rng.chance(0.2);
        let which = if self.hostile {
            self.rng.below(34)
        } else {
            self.guided(state)
        };
        let (name, status): (&'static str, c_int) = unsafe {
            match which {
                0 => {
                    let p = (a.get_types_platform)();
                    assert_eq!(CStr::from_ptr(p), c"default");
                    ("fmi2GetTypesPlatform", OK)
                }
                1 => {
                    let p = (a.get_version)();
                    assert_eq!(CStr::from_ptr(p), c"2.0");
                    ("fmi2GetVersion", OK)
                }
                2 => {
                    let n = self.rng.below(7);
                    let mut cats: Vec<*const c_char> = (0..n)
                        .map(|_| {
                            if self.rng.chance(0.05) {
                                std::ptr::null()
                            } else if self.rng.chance(0.8) {
                                CATEGORIES[self.rng.below(5)].as_ptr()
                            } else {
                                self.rng.pick(&CATEGORIES).as_ptr()
                            }
                        })
                        .collect();
                    let p = self.maybe_null(&mut cats);
                    let on = self.rng.pick(&[0, 1, 2, -1]);
                    ("fmi2SetDebugLogging", (a.set_debug_logging)(c, on, n, p))
                }
                3 => {
                    self.instantiate();
                    return;
                }
                4 => {
                    if let Some(k) = k
                        && self.rng.chance(0.05)
                    {
                        self.free_instance(k);
                    } else if k.is_none() {
                        (a.free_instance)(std::ptr::null_mut());
                        self.tally.calls += 1;
                    }
                    return;
                }
                5 => {
                    let start = if self.rng.chance(0.8) {
                        0.0
                    } else {
                        real(&mut self.rng, 1.0)
                    };
                    let stop = if self.rng.chance(0.5) {
                        10.0
                    } else {
                        real(&mut self.rng, 1.0)
                    };
                    let s = (a.setup_experiment)(
                        c,
                        self.rng.below(2) as c_int,
                        real(&mut self.rng, 1e-6),
                        start,
                        self.rng.pick(&[0, 0, 1, 7]),
                        stop,
                    );
                    if s == OK
                        && let Some(k) = k
                    {
                        self.pool[k].time = start;
                    }
                    ("fmi2SetupExperiment", s)
                }
                6 => (
                    "fmi2EnterInitializationMode",
                    (a.enter_initialization_mode)(c),
                ),
                7 => {
                    let s = (a.exit_initialization_mode)(c);
                    if s == OK {
                        self.tally.initializations_ok += 1;
                    }
                    ("fmi2ExitInitializationMode", s)
                }
                8 => ("fmi2Terminate", (a.terminate)(c)),
                9 => {
                    let s = (a.reset)(c);
                    if s == OK
                        && let Some(k) = k
                    {
                        self.pool[k].time = 0.0;
                    }
                    ("fmi2Reset", s)
                }
                10 => {
                    let n = if self.hostile {
                        count(&mut self.rng)
                    } else {
                        16
                    };
                    let mut v = if self.hostile {
                        self.vrs(n)
                    } else {
                        (0..16).collect()
                    };
                    let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); n];
                    let pv = self.maybe_null(&mut v);
                    let po = self.maybe_null(&mut out);
                    let s = (a.get_real)(c, pv, n, po);
                    if s == OK && n > 0 {
                        for (r, x) in v.iter().zip(&out) {
                            if real_outputs().any(|o| o == *r) && !x.is_finite() {
                                let inst = k.map(|k| &self.pool[k]);
                                self.fail("fmi2GetReal", &format!("output vr {r} = {x}"), inst);
                            }
                        }
                    }
                    ("fmi2GetReal", s)
                }
                11 | 12 => {
                    let n = count(&mut self.rng);
                    let mut v = self.vrs(n);
                    let mut out = vec![0 as c_int; n];
                    let pv = self.maybe_null(&mut v);
                    let po = self.maybe_null(&mut out);
                    if which == 11 {
                        ("fmi2GetInteger", (a.get_integer)(c, pv, n, po))
                    } else {
                        ("fmi2GetBoolean", (a.get_boolean)(c, pv, n, po))
                    }
                }
                13 => {
                    let n = count(&mut self.rng);
                    let mut v = self.vrs(n);
                    let mut out = vec![std::ptr::null::<c_char>(); n];
                    let pv = self.maybe_null(&mut v);
                    let po = self.maybe_null(&mut out);
                    let s = (a.get_string)(c, pv, n, po);
                    if s == OK && !po.is_null() {
                        for p in &out {
                            // Touch every byte: a dangling pointer would show under valgrind.
                            assert!(!p.is_null(), "fmi2GetString returned NULL with OK");
                            let _ = CStr::from_ptr(*p).to_bytes().len();
                        }
                    }
                    ("fmi2GetString", s)
                }
                14 => {
                    let mut v = self.typed_vrs(0, state);
                    let n = v.len();
                    let mut x: Vec<f64> = v.iter().map(|r| self.real_for(*r)).collect();
                    let pv = self.maybe_null(&mut v);
                    let px = self.maybe_null(&mut x);
                    ("fmi2SetReal", (a.set_real)(c, pv, n, px))
                }
                15 | 16 => {
                    let mut v = self.typed_vrs(1, state);
                    let n = v.len();
                    let mut x: Vec<c_int> = (0..n).map(|_| integer(&mut self.rng)).collect();
                    let pv = self.maybe_null(&mut v);
                    let px = self.maybe_null(&mut x);
                    if which == 15 {
                        ("fmi2SetInteger", (a.set_integer)(c, pv, n, px))
                    } else {
                        ("fmi2SetBoolean", (a.set_boolean)(c, pv, n, px))
                    }
                }
                17 => {
                    let n = if self.hostile {
                        count(&mut self.rng).min(4)
                    } else {
                        1
                    };
                    let mut v: Vec<u32> = (0..n)
                        .map(|_| {
                            if self.rng.chance(0.5) {
                                vr("pitting.custom")
                            } else {
                                value_reference(&mut self.rng)
                            }
                        })
                        .collect();
                    let long = "2.0,5,0.3,0.2,0.3; ".repeat(300);
                    let owned: Vec<CString> = (0..n)
                        .map(|_| {
                            if self.rng.chance(0.1) {
                                CString::new(long.clone()).unwrap()
                            } else {
                                CString::new(self.rng.pick(&STRINGS)).unwrap()
                            }
                        })
                        .collect();
                    let mut ptrs: Vec<*const c_char> = owned
                        .iter()
                        .map(|s| {
                            if self.rng.chance(0.05) {
                                std::ptr::null()
                            } else {
                                s.as_ptr()
                            }
                        })
                        .collect();
                    let pv = self.maybe_null(&mut v);
                    let px = self.maybe_null(&mut ptrs);
                    ("fmi2SetString", (a.set_string)(c, pv, n, px))
                }
                18 => {
                    let mut handle: C = std::ptr::null_mut();
                    let reuse = !self.handles.is_empty() && self.rng.chance(0.3);
                    if reuse {
                        handle = self.handles[self.rng.below(self.handles.len())];
                    }
                    let p: *mut C = if self.rng.chance(0.05) {
                        std::ptr::null_mut()
                    } else {
                        &mut handle
                    };
                    let s = (a.get_fmu_state)(c, p);
                    if s == OK && !reuse {
                        assert!(!handle.is_null());
                        self.handles.push(handle);
                    }
                    ("fmi2GetFMUstate", s)
                }
                19 => {
                    let h = self.handle_or_null();
                    let s = (a.set_fmu_state)(c, h);
                    if s == OK
                        && let Some(k) = k
                    {
                        let mut t = 0.0;
                        (a.get_real_status)(c, 2, &mut t);
                        self.pool[k].time = t;
                        self.pool[k].sink.take();
                    }
                    ("fmi2SetFMUstate", s)
                }
                20 => {
                    let s = if self.rng.chance(0.1) {
                        (a.free_fmu_state)(c, std::ptr::null_mut())
                    } else if self.handles.is_empty() || self.rng.chance(0.1) {
                        let mut h: C = std::ptr::null_mut();
                        (a.free_fmu_state)(c, &mut h)
                    } else {
                        let i = self.rng.below(self.handles.len());
                        let mut h = self.handles[i];
                        let s = (a.free_fmu_state)(c, &mut h);
                        if s == OK {
                            assert!(h.is_null(), "fmi2FreeFMUstate did not write NULL back");
                            self.handles.swap_remove(i);
                        }
                        s
                    };
                    ("fmi2FreeFMUstate", s)
                }
                21 => {
                    let h = self.handle_or_null();
                    let mut size = 0usize;
                    let p: *mut usize = if self.rng.chance(0.05) {
                        std::ptr::null_mut()
                    } else {
                        &mut size
                    };
                    (
                        "fmi2SerializedFMUstateSize",
                        (a.serialized_fmu_state_size)(c, h, p),
                    )
                }
                22 => {
                    let h = self.handle_or_null();
                    let mut size = 0usize;
                    if !h.is_null() {
                        (a.serialized_fmu_state_size)(c, h, &mut size);
                    }
                    let size = match self.rng.below(5) {
                        0 => size.saturating_sub(1),
                        1 => size + 1,
                        2 => 0,
                        _ => size,
                    };
                    let mut buf = vec![0u8; size];
                    let pb: *mut c_char = if self.rng.chance(0.05) {
                        std::ptr::null_mut()
                    } else {
                        buf.as_mut_ptr().cast()
                    };
                    let s = (a.serialize_fmu_state)(c, h, pb, size);
                    if s == OK && self.blobs.len() < 24 {
                        self.blobs.push(buf);
                    }
                    ("fmi2SerializeFMUstate", s)
                }
                23 => {
                    let blob = self.hostile_blob();
                    let mut h: C = std::ptr::null_mut();
                    let p: *mut C = if self.rng.chance(0.05) {
                        std::ptr::null_mut()
                    } else {
                        &mut h
                    };
                    let (buf, size) = if self.rng.chance(0.04) {
                        (std::ptr::null(), blob.len().max(1))
                    } else {
                        (blob.as_ptr().cast::<c_char>(), blob.len())
                    };
                    let s = (a.de_serialize_fmu_state)(c, buf, size, p);
                    if s == OK {
                        assert!(!h.is_null());
                        self.handles.push(h);
                    }
                    ("fmi2DeSerializeFMUstate", s)
                }
                24 => {
                    let n = count(&mut self.rng);
                    let mut v = self.vrs(n);
                    let mut x = vec![0.0; n];
                    let mut y = vec![0.0; n];
                    let (pv, px, py) = (
                        self.maybe_null(&mut v),
                        self.maybe_null(&mut x),
                        self.maybe_null(&mut y),
                    );
                    (
                        "fmi2GetDirectionalDerivative",
                        (a.get_directional_derivative)(c, pv, n, pv, n, px, py),
                    )
                }
                25 | 26 => {
                    let n = count(&mut self.rng);
                    let mut v = self.vrs(n);
                    let mut order: Vec<c_int> = (0..n).map(|_| integer(&mut self.rng)).collect();
                    let mut x = vec![1.0; n];
                    let (pv, po, px) = (
                        self.maybe_null(&mut v),
                        self.maybe_null(&mut order),
                        self.maybe_null(&mut x),
                    );
                    if which == 25 {
                        (
                            "fmi2SetRealInputDerivatives",
                            (a.set_real_input_derivatives)(c, pv, n, po, px),
                        )
                    } else {
                        (
                            "fmi2GetRealOutputDerivatives",
                            (a.get_real_output_derivatives)(c, pv, n, po, px),
                        )
                    }
                }
                27 => return self.do_step(k),
                100 => {
                    // Finite but absurd: the state overflows within the next step (Discard).
                    ("fmi2SetReal", (a.set_real)(c, &vr("pinion.tau"), 1, &1e300))
                }
                28 => ("fmi2CancelStep", (a.cancel_step)(c)),
                29..=33 => {
                    let kind = if self.rng.chance(0.8) {
                        self.rng.below(4) as c_int
                    } else {
                        integer(&mut self.rng)
                    };
                    let null = self.rng.chance(0.05);
                    let mut i: c_int = 0;
                    let mut r: f64 = 0.0;
                    let mut s: *const c_char = std::ptr::null();
                    let pi: *mut c_int = if null { std::ptr::null_mut() } else { &mut i };
                    match which {
                        29 => ("fmi2GetStatus", (a.get_status)(c, kind, pi)),
                        30 => (
                            "fmi2GetRealStatus",
                            (a.get_real_status)(
                                c,
                                kind,
                                if null { std::ptr::null_mut() } else { &mut r },
                            ),
                        ),
                        31 => ("fmi2GetIntegerStatus", (a.get_integer_status)(c, kind, pi)),
                        32 => ("fmi2GetBooleanStatus", (a.get_boolean_status)(c, kind, pi)),
                        _ => (
                            "fmi2GetStringStatus",
                            (a.get_string_status)(
                                c,
                                kind,
                                if null { std::ptr::null_mut() } else { &mut s },
                            ),
                        ),
                    }
                }
                _ => unreachable!(),
            }
        };
        self.check(name, status, k);
    }

    fn do_step(&mut self, k: Option<usize>) {
        let c = self.c(k);
        let t = k.map_or(0.0, |k| self.pool[k].time);
        let hostile = self.hostile;
        let h = match if hostile { self.rng.below(20) } else { 5 } {
            0 => self.rng.pick(&[0.0, -0.0, -1e-4, -1.0]),
            1 => self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            2 => self.rng.pick(&[5e-324, 1e-300, 1e-12]),
            3 => self.rng.pick(&[1e300, f64::MAX, 1e10, 1e3]),
            4 => self.rng.pick(&[1e-2, 3e-2]),
            _ => self.rng.pick(&[1e-4, 1.0 / 51200.0, 5e-4]),
        };
        let tc = match if hostile { self.rng.below(10) } else { 5 } {
            0 => self.rng.pick(&[f64::NAN, f64::INFINITY, -1.0, 1e300]),
            1 => t + self.rng.pick(&[1e-3, -1e-3, 1.0, t * 1e-6 + 1e-7]),
            2 => t * (1.0 + 1e-13), // fmpy-style rounding: must be accepted
            _ => t,
        };
        let status = unsafe { (self.api.do_step)(c, tc, h, self.rng.below(2) as c_int) };
        if let Some(k) = k {
            if status == OK {
                self.pool[k].time = tc + h;
                self.tally.steps_ok += 1;
            } else if status == DISCARD {
                self.tally.steps_discarded += 1;
            }
        }
        self.check("fmi2DoStep", status, k);
    }

    fn handle_or_null(&mut self) -> C {
        if self.handles.is_empty() || self.rng.chance(0.08) {
            std::ptr::null_mut()
        } else {
            self.handles[self.rng.below(self.handles.len())]
        }
    }

    /// A valid blob from the pool, or a corrupted, truncated, extended, random or empty one.
    fn hostile_blob(&mut self) -> Vec<u8> {
        let mut b = if self.blobs.is_empty() {
            Vec::new()
        } else {
            self.blobs[self.rng.below(self.blobs.len())].clone()
        };
        match self.rng.below(8) {
            0 if !b.is_empty() => {
                let i = self.rng.below(b.len() * 8);
                b[i / 8] ^= 1 << (i % 8);
            }
            1 => b.truncate(self.rng.below(b.len() + 1)),
            2 => b.extend((0..self.rng.below(64) + 1).map(|_| self.rng.next() as u8)),
            3 => {
                b = (0..self.rng.below(2048))
                    .map(|_| self.rng.next() as u8)
                    .collect()
            }
            4 => b.clear(),
            _ => {}
        }
        b
    }

    fn finish(&mut self) {
        while !self.pool.is_empty() {
            self.free_instance(self.pool.len() - 1);
        }
        // Snapshot handles outlive instances; free them through a fresh one.
        if !self.handles.is_empty() {
            self.instantiate_plain();
            let c = self.pool[0].c;
            for mut h in std::mem::take(&mut self.handles) {
                assert_eq!(unsafe { (self.api.free_fmu_state)(c, &mut h) }, OK);
                self.tally.calls += 1;
            }
            self.free_instance(0);
        }
    }

    fn instantiate_plain(&mut self) {
        let sink = Box::new(LogSink::default());
        let cb = host::callbacks(&sink);
        let c = unsafe {
            (self.api.instantiate)(
                c"fuzz".as_ptr(),
                1,
                self.guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        self.tally.calls += 1;
        self.pool.push(Inst {
            c,
            sink,
            has_logger: true,
            time: 0.0,
        });
    }
}

#[test]
fn random_call_sequences_never_panic_and_always_recover() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        PANICS.fetch_add(1, Ordering::SeqCst);
        default_hook(info);
    }));
    let seeds: Vec<u64> = match std::env::var("ROBUSTNESS_SEED") {
        Ok(s) => vec![s.parse().expect("ROBUSTNESS_SEED must be a u64")],
        Err(_) => vec![1, 2, 3, 4, 0xC0FFEE],
    };
    let per_seed: u64 = std::env::var("ROBUSTNESS_CALLS")
        .map(|s| s.parse().expect("ROBUSTNESS_CALLS must be a number"))
        .unwrap_or(24_000);
    let mut total = Tally::default();
    for seed in &seeds {
        let mut f = Fuzzer::new(*seed);
        let mut next_episode = 2_000;
        while f.tally.calls < per_seed {
            f.one_call();
            if f.tally.calls >= next_episode && !f.pool.is_empty() {
                next_episode += 2_000;
                // End of an episode: recover and free one instance.
                let k = f.rng.below(f.pool.len());
                f.free_instance(k);
            }
        }
        f.finish();
        let t = &f.tally;
        total.calls += t.calls;
        for i in 0..4 {
            total.by_status[i] += t.by_status[i];
        }
        for i in 0..9 {
            total.states[i] += t.states[i];
        }
        for (k, v) in &t.by_function {
            *total.by_function.entry(k).or_default() += v;
        }
        for (k, v) in &t.slowest {
            let slot = total.slowest.entry(k).or_default();
            *slot = (*slot).max(*v);
        }
        total.steps_ok += t.steps_ok;
        total.steps_discarded += t.steps_discarded;
        total.initializations_ok += t.initializations_ok;
        total.recoveries += t.recoveries;
    }
    assert_eq!(
        PANICS.load(Ordering::SeqCst),
        0,
        "a panic occurred (caught or not)"
    );
    println!(
        "fuzz: {} calls over {} seeds; status OK/Warning/Discard/Error = {:?}; \
         {} successful initializations, {} OK and {} discarded steps, {} reset recoveries",
        total.calls,
        seeds.len(),
        total.by_status,
        total.initializations_ok,
        total.steps_ok,
        total.steps_discarded,
        total.recoveries
    );
    let names: Vec<_> = State::ALL.iter().map(|s| s.name()).collect();
    println!(
        "fuzz: calls ending in each state {:?}",
        names.iter().zip(total.states).collect::<Vec<_>>()
    );
    println!("fuzz: calls per function {:?}", total.by_function);
    println!("fuzz: slowest call per function {:?}", total.slowest);
    assert_eq!(
        total.by_function.len(),
        34,
        "every function was called: {:?}",
        total.by_function.keys()
    );
    if std::env::var("ROBUSTNESS_CALLS").is_err() && std::env::var("ROBUSTNESS_SEED").is_err() {
        assert!(total.calls >= 100_000, "only {} calls", total.calls);
    }
    for s in [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
    ] {
        assert!(
            total.states[s as usize] > 100,
            "state {} rarely reached",
            s.name()
        );
    }
    assert!(total.steps_ok > 1_000 && total.steps_discarded > 0 && total.initializations_ok > 100);
}

/// Steps that used to hang the host (found by the fuzzer): each costs far more integrator work
/// than any real step, so it is refused with fmi2Error, the state is kept, and reset recovers.
#[test]
fn hostile_steps_are_refused_quickly_and_the_instance_recovers() {
    let a = api();
    let g = guid::<GearFmu>();
    type Setup = fn(&host::Slave);
    let cases: [(&str, Setup, f64, &str); 5] = [
        ("huge step", |_| {}, 1e10, "use shorter communication steps"),
        (
            "max step 1e-300",
            |s| assert_eq!(s.set_real(vr("solver.max_step"), 1e-300), OK),
            1e-4,
            "integrator steps",
        ),
        ("torque 1e12 N·m", |_| {}, 1e-4, "tooth breakpoints"),
        (
            "start speed 1e12 rad/s",
            |s| assert_eq!(s.set_real(vr("pinion.w_start"), 1e12), OK),
            1e-4,
            "tooth breakpoints",
        ),
        (
            "step of f64::MAX",
            |_| {},
            f64::MAX,
            "use shorter communication steps",
        ),
    ];
    for (what, setup, h, needle) in cases {
        let s = host::Slave::new(a, &g, false);
        setup(&s);
        assert_eq!(s.initialize(), OK, "{what}");
        if what.starts_with("torque") {
            assert_eq!(s.set_real(vr("pinion.tau"), 1e12), OK);
        }
        let phi = s.real(vr("pinion.phi"));
        assert_eq!(s.step(0.0, h), ERROR, "{what}");
        assert!(s.log_contains(needle), "{what}: {:?}", s.sink.take());
        assert_eq!(s.real(vr("pinion.phi")), phi, "{what}: state kept");
        assert_eq!(unsafe { (a.reset)(s.c) }, OK, "{what}");
        assert_eq!(s.initialize(), OK, "{what}");
        assert_eq!(s.step(0.0, 1e-3), OK, "{what}");
    }
}
