//! What every fuzz input is checked for, one function per target. Each panics (a libFuzzer
//! crash) when the code under test crashes, answers `fmi2Fatal` (the C API's answer to a
//! caught panic), refuses without logging why, hands out a non-finite output with `fmi2OK`,
//! or misreads a serialized state. Included by `fuzz/src/lib.rs` and by
//! `tests/fuzz_regressions.rs`, which replays the committed crash inputs.

use std::cell::RefCell;
use std::ffi::{CString, c_char, c_int};

use fmi_glue::hash::fnv1a_64;
use fmi_glue::snapshot::{FORMAT_VERSION, ModelIdentity, Snapshot};
use fmi_glue::{Access, BaseType, Model, State, capi, guid};
use model_description::ModelDescription;
use pitted_gear_pair::fmu::GearFmu;
use pitted_gear_pair::geometry::GearPair;
use pitted_gear_pair::pitting::PitLayout;

use crate::support::host::{Api, C, ERROR, FATAL, OK, Slave};

const WARNING: c_int = 1;
const DISCARD: c_int = 2;
/// fmi2Error and fmi2Warning must come with a logged message of that status.
const LOGGED: [c_int; 2] = [WARNING, ERROR];

fn api() -> Api {
    crate::api_in_process!(pitted_gear_pair::fmu)
}

fn types() -> Vec<BaseType> {
    GearFmu::variables()
        .iter()
        .map(|v| v.access.base_type())
        .collect()
}

/// Snapshot targets read a mode byte first. Bit 0 set: the blob's length field and checksum
/// are rewritten to fit, so that mutations reach the body's decoding, the setters and the
/// model's `load_state` instead of stopping at the checksum (which no fuzzer forges).
fn snapshot_input(data: &[u8]) -> Option<Vec<u8>> {
    let (&mode, blob) = data.split_first()?;
    let mut blob = blob.to_vec();
    if mode & 1 != 0 && blob.len() >= 28 {
        let n = blob.len();
        blob[12..20].copy_from_slice(&(n as u64).to_le_bytes());
        let sum = fnv1a_64(&blob[..n - 8]);
        blob[n - 8..].copy_from_slice(&sum.to_le_bytes());
    }
    Some(blob)
}

/// A refusal (or warning) is logged with its status; returns the messages logged with it.
fn assert_logged(s: &Slave, status: c_int, what: &str) -> Vec<String> {
    assert_ne!(status, FATAL, "{what}: fmi2Fatal (a caught panic?)");
    if !LOGGED.contains(&status) {
        return Vec::new();
    }
    let lines = s.sink.take();
    assert!(
        lines
            .iter()
            .any(|l| l.status == status && !l.message.is_empty()),
        "{what} returned {status} without logging a message: {lines:?}"
    );
    lines.into_iter().map(|l| l.message).collect()
}

/// Every real variable read with fmi2OK is finite.
fn assert_reals_finite(s: &Slave, what: &str) {
    let n = GearFmu::variables().len();
    let vrs: Vec<u32> = (0..n as u32)
        .filter(|&r| matches!(GearFmu::variables()[r as usize].access, Access::Real { .. }))
        .collect();
    let mut x = vec![0.0; vrs.len()];
    let status = unsafe { (s.api.get_real)(s.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
    assert_logged(s, status, what);
    if status == OK {
        for (r, x) in vrs.iter().zip(&x) {
            assert!(
                x.is_finite(),
                "{what}: `{}` = {x} read with fmi2OK",
                GearFmu::variables()[*r as usize].name
            );
        }
    }
}

fn state(s: &Slave) -> State {
    unsafe { capi::state_of::<GearFmu>(s.c) }
}

fn time(s: &Slave) -> f64 {
    unsafe { capi::instance_of::<GearFmu>(s.c) }.time()
}

/// `h`, shortened to `grid_steps` internal steps (`solver.max_step`) where the FMU would take
/// it. A step the FMU accepts may cost up to the dynamics' work budget per internal step, so a
/// request over thousands of them (a fuzzed `solver.max_step` of nanoseconds, a 1 s step) is
/// legitimate work that outlasts the one-second timeout in the instrumented build. Bounding the
/// request bounds every input's cost by the budget, so a timeout means code that escapes the
/// budget. Steps the FMU refuses (not finite, not positive, beyond its absolute cap) pass as
/// they are: the refusal is what is tested.
fn bounded_step(s: &Slave, h: f64, grid_steps: f64) -> f64 {
    let vr = pitted_gear_pair::fmu::vr("solver.max_step");
    let mut max_step = f64::NAN;
    if unsafe { (s.api.get_real)(s.c, &vr, 1, &mut max_step) } != OK {
        return h;
    }
    let accepted = h.is_finite()
        && h > 0.0
        && max_step.is_finite()
        && max_step > 0.0
        && h / max_step <= pitted_gear_pair::dynamics::MAX_STEPS_PER_ADVANCE as f64;
    if accepted {
        h.min(grid_steps * max_step)
    } else {
        h
    }
}

/// Deserializes and sets `blob`: the first status that is not OK (or OK), with the messages
/// its refusal logged.
fn restore_logged(s: &Slave, blob: &[u8], what: &str) -> (c_int, Vec<String>) {
    let mut st: C = std::ptr::null_mut();
    let status = unsafe {
        (s.api.de_serialize_fmu_state)(s.c, blob.as_ptr().cast::<c_char>(), blob.len(), &mut st)
    };
    let messages = assert_logged(s, status, what);
    if status != OK {
        assert!(st.is_null(), "{what}: a refused blob left a handle");
        assert_eq!(status, ERROR, "{what}: refusal is not fmi2Error");
        return (status, messages);
    }
    let status = unsafe { (s.api.set_fmu_state)(s.c, st) };
    let messages = assert_logged(s, status, what);
    assert_eq!(unsafe { (s.api.free_fmu_state)(s.c, &mut st) }, OK);
    (status, messages)
}

struct Host {
    slave: Slave,
    reference: Vec<u8>,
}

thread_local! {
    /// One initialized instance for all inputs: building the stiffness tables costs
    /// milliseconds, and restoring the reference snapshot before each input (tables reused)
    /// puts the instance in the same state whatever earlier inputs did.
    static HOST: RefCell<Option<Host>> = const { RefCell::new(None) };
}

/// Target `snapshot_capi`: a blob through fmi2DeSerializeFMUstate + fmi2SetFMUstate into an
/// initialized instance, then a few steps. Refused blobs are refused with fmi2Error and a
/// message; an accepted one restores to a fixed point (serialize → restore → serialize gives
/// the same bytes) and steps to finite outputs or refuses the step. Whatever the blob did,
/// the instance then restores the state it started from: that check belongs to this input,
/// not to the next one, so a failing input reproduces on its own.
pub fn snapshot_capi(data: &[u8]) {
    let Some(blob) = snapshot_input(data) else {
        return;
    };
    HOST.with(|h| {
        let mut h = h.borrow_mut();
        let host = h.get_or_insert_with(|| {
            let slave = Slave::new(api(), &guid::<GearFmu>(), false);
            assert_eq!(slave.initialize(), OK);
            let reference = slave.serialize();
            Host { slave, reference }
        });
        let s = &host.slave;
        s.sink.take();
        restore_and_step(s, &blob);
        let (status, refusal) = restore_logged(s, &host.reference, "reference");
        assert_eq!(
            status, OK,
            "the starting state is refused after the blob: {refusal:?}"
        );
        s.sink.take();
    });
}

fn restore_and_step(s: &Slave, blob: &[u8]) {
    if restore_logged(s, blob, "fuzzed blob").0 != OK {
        return;
    }
    assert_ne!(state(s), State::Fatal);
    let first = s.serialize();
    let (status, refusal) = restore_logged(s, &first, "re-serialized blob");
    assert_eq!(
        status, OK,
        "the instance's own state is refused: {refusal:?}"
    );
    assert_eq!(s.serialize(), first, "restoring is not a fixed point");
    if state(s) != State::StepComplete {
        return;
    }
    assert_reals_finite(s, "restored outputs");
    // A forged state may spend the whole budget of every internal step: one or two per call.
    let h = bounded_step(s, 1.0 / 51_200.0, 2.0);
    for _ in 0..3 {
        let status = s.step(time(s), h);
        assert_logged(s, status, "step after restore");
        if !matches!(status, OK | WARNING) {
            break;
        }
        assert_reals_finite(s, "outputs after a step");
    }
}

/// Target `snapshot_decode`: `fmi_glue::snapshot::Snapshot::decode` with the gear model's
/// identity and table. Never panics; what it accepts re-encodes to the same bytes (in the
/// current format; apart from the stop-time slot, which is not read when no stop time is
/// defined), and the re-encoding decodes to the same snapshot.
pub fn snapshot_decode(data: &[u8]) {
    let Some(blob) = snapshot_input(data) else {
        return;
    };
    let id = ModelIdentity::of::<GearFmu>();
    let types = types();
    let snap = match Snapshot::decode(&blob, &id, &types) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let again = snap.encode(&id);
    let decoded_again = Snapshot::decode(&again, &id, &types).expect("re-encoding refused");
    assert_eq!(
        decoded_again.encode(&id),
        again,
        "decode(encode(s)) differs from s"
    );
    let version = u32::from_le_bytes(blob[8..12].try_into().expect("4 bytes"));
    if version == FORMAT_VERSION {
        let mut expected = blob.clone();
        if snap.stop_time.is_none() {
            // header, three writer strings, state and flags, start time and time
            let stop = 28 + 6 + id.model.len() + id.version.len() + id.guid.len() + 2 + 16;
            expected[stop..stop + 8].fill(0);
            let n = expected.len();
            let sum = fnv1a_64(&expected[..n - 8]);
            expected[n - 8..].copy_from_slice(&sum.to_le_bytes());
        }
        assert_eq!(
            again, expected,
            "re-encoding differs from the accepted blob"
        );
    }
}

/// Target `pitting_custom`: the `pitting.custom` text as the FMU reads it (`GearFmu::layout`,
/// which also caps the pit count), then the validation against the default pinion tooth. A
/// parsed layout prints and re-parses to itself (the documented exact round trip); a valid one
/// has finite, sorted breakpoints and removes a finite width within the face everywhere.
pub fn pitting_custom(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut fmu = GearFmu::default();
    fmu.pitting_custom = text.to_owned();
    let layout = match fmu.layout() {
        Ok(l) => l,
        Err(e) => {
            assert!(e.to_string().contains("pitting.custom"), "{e}");
            return;
        }
    };
    if !text.trim().is_empty() {
        let printed = layout.to_string();
        let reparsed: PitLayout = printed.parse().expect("printed layout does not parse");
        assert_eq!(reparsed, layout, "round trip through {printed:?}");
    }
    let pair = GearPair::new(fmu.geometry).expect("default geometry");
    if let Err(e) = layout.validate(&pair) {
        assert!(!e.to_string().is_empty());
        return;
    }
    let heights = layout.breakpoint_heights();
    assert!(heights.iter().all(|h| h.is_finite()), "{heights:?}");
    assert!(heights.windows(2).all(|w| w[0] <= w[1]), "{heights:?}");
    let face = fmu.geometry.face_width;
    let mut scratch = Vec::new();
    let top = pair.contact(pair.engagement_angle()).pinion.height;
    let probes = heights
        .iter()
        .copied()
        .chain((0..=16).map(|k| top * f64::from(k) / 16.0));
    for x in probes {
        let r = layout.removed_at(x, &mut scratch);
        for v in [r.width, r.area, r.depth_moment1, r.depth_moment2] {
            assert!(v.is_finite() && v >= 0.0, "removed_at({x}) = {r:?}");
        }
        assert!(r.width <= face * (1.0 + 1e-12), "removed_at({x}) = {r:?}");
    }
}

/// Target `model_description`: any text through the FMI 2.0 reader. Never panics; what it
/// reads, it writes, and writing is a fixed point (read(write(md)) writes the same text).
pub fn model_description(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(md) = ModelDescription::from_xml(text) else {
        return;
    };
    let _ = md.variable_at(0);
    let Ok(written) = md.to_xml() else {
        return;
    };
    let reread = ModelDescription::from_xml(&written)
        .unwrap_or_else(|e| panic!("written document does not read back: {e}\n{written}"));
    let rewritten = reread.to_xml().expect("re-read document does not write");
    assert_eq!(rewritten, written, "writing is not a fixed point");
}

/// Reads the fuzzer's bytes as the call-sequence interpreter's program.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    fn u32(&mut self) -> u32 {
        let mut a = [0u8; 4];
        for x in &mut a {
            *x = self.u8().unwrap_or(0);
        }
        u32::from_le_bytes(a)
    }
    /// A value reference: mostly a valid one, sometimes one past the table or arbitrary.
    fn vr(&mut self) -> u32 {
        let n = GearFmu::variables().len() as u32;
        match self.u8().unwrap_or(0) {
            0xff => self.u32(),
            b => u32::from(b) % (n + 2),
        }
    }
    /// A real: a special value, a scale of the variable's start value, or raw bits.
    fn real(&mut self, typical: f64) -> f64 {
        let b = self.u8().unwrap_or(0);
        match b % 8 {
            0 => [
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                f64::MAX,
                f64::MIN_POSITIVE,
                5e-324,
            ][usize::from(b / 8 % 8)],
            1 => f64::from_bits(u64::from(self.u32()) << 32 | u64::from(self.u32())),
            _ => typical * (f64::from(self.u8().unwrap_or(128)) - 64.0) / 64.0,
        }
    }
    fn step(&mut self) -> f64 {
        let b = self.u8().unwrap_or(0);
        match b % 8 {
            0 => [0.0, -1e-5, f64::NAN, f64::INFINITY, 1e-300, 1e300, 0.1, 1.0]
                [usize::from(b / 8 % 8)],
            _ => f64::from(b) * 1e-6,
        }
    }
}

const STRINGS: [&str; 8] = [
    "",
    "1.9,5,0.3,0.2,0.4",
    "1.9,5,0.3,0.2,0.4; 2.3,10,0.3,0.2,0.4",
    "1.9,5,0.3,0.2,0.4;",
    "nan,5,0.3,0.2,0.4",
    "1.9,5,0.3,0.2,9",
    "0,0,0,0,0",
    "1e400,1,1,1,1",
];

/// fmi2ExitInitializationMode builds the stiffness tables (milliseconds); a few per input
/// keep every input far below the one-second timeout.
const MAX_INITIALIZATIONS: usize = 3;
const MAX_CALLS: usize = 96;

/// Target `call_sequence`: the bytes are a program of C-API calls on one fresh instance
/// (set-up, initialization, get/set of any value reference with NaN/inf/raw values, steps of
/// any size at the right or a wrong time, FMU state get/set/serialize, terminate, reset).
/// Every call answers something other than fmi2Fatal, logs its warnings and errors, and every
/// real read with fmi2OK is finite; a discarded step leaves stepFailed; at the end every state
/// handle frees and fmi2Reset works. (A default run after the reset would build the tables
/// once more per input; `tests/robustness_fuzz.rs` checks that after each of its episodes.)
pub fn call_sequence(data: &[u8]) {
    let s = Slave::new(api(), &guid::<GearFmu>(), false);
    let a = s.api;
    let mut b = Bytes(data);
    let mut states: Vec<C> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut inits = 0;
    let defaults = GearFmu::default();
    for _ in 0..MAX_CALLS {
        let Some(op) = b.u8() else { break };
        s.sink.take();
        let status = unsafe {
            match op % 20 {
                0 => {
                    let stop = b.u8().unwrap_or(0);
                    (a.setup_experiment)(
                        s.c,
                        0,
                        0.0,
                        b.real(1.0),
                        c_int::from(stop & 1),
                        b.real(1.0),
                    )
                }
                1 => (a.enter_initialization_mode)(s.c),
                2 => {
                    if inits >= MAX_INITIALIZATIONS {
                        continue;
                    }
                    inits += 1;
                    (a.exit_initialization_mode)(s.c)
                }
                3 | 4 => {
                    let r = b.vr();
                    let typical = match GearFmu::variables().get(r as usize) {
                        Some(v) => match v.value(&defaults) {
                            fmi_glue::Value::Real(x) if x != 0.0 => x,
                            _ => 1.0,
                        },
                        None => 1.0,
                    };
                    let x = b.real(typical);
                    (a.set_real)(s.c, &r, 1, &x)
                }
                5 => {
                    let r = b.vr();
                    let x = match b.u8().unwrap_or(0) {
                        0xff => b.u32() as c_int,
                        v => c_int::from(v % 64),
                    };
                    (a.set_integer)(s.c, &r, 1, &x)
                }
                6 => {
                    let r = b.vr();
                    let x = c_int::from(b.u8().unwrap_or(0) % 3);
                    (a.set_boolean)(s.c, &r, 1, &x)
                }
                7 => {
                    let r = b.vr();
                    let text = STRINGS[usize::from(b.u8().unwrap_or(0)) % STRINGS.len()];
                    let text = CString::new(text).expect("no NUL");
                    let p = text.as_ptr();
                    (a.set_string)(s.c, &r, 1, &p)
                }
                8..=10 => {
                    let now = time(&s);
                    let t = if b.u8().unwrap_or(0) % 8 == 0 {
                        now + b.real(1e-3)
                    } else {
                        now
                    };
                    let h = bounded_step(&s, b.step(), 16.0);
                    (a.do_step)(s.c, t, h, 1)
                }
                11 => {
                    assert_reals_finite(&s, "fmi2GetReal");
                    OK
                }
                12 => {
                    let r = b.vr();
                    let mut i: c_int = 0;
                    let st = (a.get_integer)(s.c, &r, 1, &mut i);
                    assert_logged(&s, st, "fmi2GetInteger");
                    let mut p: *const c_char = std::ptr::null();
                    let r = b.vr();
                    let st2 = (a.get_string)(s.c, &r, 1, &mut p);
                    assert_logged(&s, st2, "fmi2GetString");
                    if st2 == OK {
                        assert!(!p.is_null(), "fmi2GetString OK with NULL");
                    }
                    // Both statuses are checked (and their log lines taken) above.
                    OK
                }
                13 => {
                    let mut st: C = std::ptr::null_mut();
                    let r = (a.get_fmu_state)(s.c, &mut st);
                    if r == OK {
                        states.push(st);
                    }
                    r
                }
                14 => match states.last() {
                    Some(&st) => (a.set_fmu_state)(s.c, st),
                    None => continue,
                },
                15 => match states.pop() {
                    Some(mut st) => (a.free_fmu_state)(s.c, &mut st),
                    None => continue,
                },
                16 => match states.last() {
                    Some(&st) => {
                        let mut n = 0usize;
                        let r = (a.serialized_fmu_state_size)(s.c, st, &mut n);
                        if r == OK {
                            let mut buf = vec![0u8; n];
                            let r = (a.serialize_fmu_state)(s.c, st, buf.as_mut_ptr().cast(), n);
                            assert_eq!(r, OK, "serialize after size OK");
                            blobs.push(buf);
                        }
                        r
                    }
                    None => continue,
                },
                17 => match blobs.last() {
                    Some(blob) => {
                        let mut blob = blob.clone();
                        // Sometimes flip one byte: the checksum must catch it.
                        let flip = b.u8().unwrap_or(0);
                        if flip & 1 != 0 && !blob.is_empty() {
                            let i = usize::from(flip / 2) % blob.len();
                            blob[i] ^= 0x10;
                        }
                        let mut st: C = std::ptr::null_mut();
                        let r = (a.de_serialize_fmu_state)(
                            s.c,
                            blob.as_ptr().cast(),
                            blob.len(),
                            &mut st,
                        );
                        if r == OK {
                            assert_eq!(flip & 1, 0, "a flipped byte was accepted");
                            states.push(st);
                        }
                        r
                    }
                    None => continue,
                },
                18 => match b.u8().unwrap_or(0) % 3 {
                    0 => (a.terminate)(s.c),
                    1 => (a.reset)(s.c),
                    _ => (a.cancel_step)(s.c),
                },
                _ => {
                    let mut x = 0.0;
                    let mut flag: c_int = 0;
                    let st = (a.get_real_status)(s.c, 2, &mut x);
                    if st == OK {
                        assert!(x.is_finite(), "lastSuccessfulTime = {x}");
                    }
                    assert_logged(&s, st, "fmi2GetRealStatus");
                    (a.get_boolean_status)(s.c, 3, &mut flag)
                }
            }
        };
        assert_logged(&s, status, &format!("op {}", op % 20));
        assert_ne!(state(&s), State::Fatal, "instance entered the fatal state");
        if status == DISCARD && (8..=10).contains(&(op % 20)) {
            // A discarded step is reported; its state is stepFailed, never stepComplete.
            assert_ne!(state(&s), State::StepComplete);
        }
    }
    for mut st in states {
        assert_eq!(unsafe { (a.free_fmu_state)(s.c, &mut st) }, OK);
    }
    assert_eq!(
        unsafe { (a.reset)(s.c) },
        OK,
        "fmi2Reset after the sequence"
    );
    s.sink.take();
}
