//! The serialized FMU state: a versioned little-endian blob.
//!
//! ```text
//! offset  size  field
//! 0       8     magic "FMI2SNAP"
//! 8       4     format version (u32) = 1
//! 12      8     total length in bytes, including the checksum (u64)
//! 20      8     FNV-1a 64 of the model's GUID (u64): rejects other models and tables
//! 28      1     state-machine state code
//! 29      1     flags: bit 0 terminated, bit 1 stop time defined
//! 30      32    start time, time, stop time, last successful time (f64 ×4)
//! 62      4     number of variables n (u32), then per variable in table order:
//!               type tag u8 (0 Real f64, 1 Integer i32, 2 Boolean u8, 3 String u32 len + UTF-8)
//! …       4     number of model-state values m (u32), then m × f64
//! end-8   8     FNV-1a 64 of every byte before it
//! ```

use crate::hash::fnv1a_64;
use crate::state::State;
use crate::variable::{BaseType, Value};

const MAGIC: &[u8; 8] = b"FMI2SNAP";
/// Current format version.
pub const FORMAT_VERSION: u32 = 1;
const HEADER_LEN: usize = 28;
const CHECKSUM_LEN: usize = 8;

/// Why a blob was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SnapshotError {
    /// Shorter than header + checksum, or shorter than its recorded length.
    #[error("serialized state is truncated ({0} bytes)")]
    Truncated(usize),
    /// Not our magic number.
    #[error("serialized state has no FMI2SNAP magic number")]
    BadMagic,
    /// A format version this binary does not read.
    #[error("serialized state has format version {0}, expected {FORMAT_VERSION}")]
    UnsupportedVersion(u32),
    /// The recorded length differs from the buffer size.
    #[error("serialized state records {recorded} bytes but {actual} were given")]
    LengthMismatch {
        /// Length in the header.
        recorded: u64,
        /// Buffer size.
        actual: usize,
    },
    /// Bit flips or other corruption.
    #[error("serialized state checksum mismatch (corrupted)")]
    BadChecksum,
    /// Written by a different model, table or version.
    #[error("serialized state belongs to a different model (GUID hash mismatch)")]
    ForeignModel,
    /// The body does not match the variable table or has invalid codes.
    #[error("serialized state is malformed: {0}")]
    Malformed(&'static str),
}

/// The decoded content of a snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// State-machine state.
    pub state: State,
    /// The model asked to stop (`fmi2Terminated`).
    pub terminated: bool,
    /// `fmi2SetupExperiment` start time.
    pub start_time: f64,
    /// Current communication point.
    pub time: f64,
    /// Stop time, if defined.
    pub stop_time: Option<f64>,
    /// End of the last successful step.
    pub last_successful_time: f64,
    /// Every variable, in table order.
    pub values: Vec<Value>,
    /// The model's own state (see `Model::save_state`).
    pub model_state: Vec<f64>,
}

impl Snapshot {
    /// Encodes for a model whose GUID hashes to `guid_hash`.
    pub fn encode(&self, guid_hash: u64) -> Vec<u8> {
        let mut b = Vec::with_capacity(128 + 9 * self.values.len() + 8 * self.model_state.len());
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        b.extend_from_slice(&0u64.to_le_bytes()); // length, patched below
        b.extend_from_slice(&guid_hash.to_le_bytes());
        b.push(self.state as u8);
        b.push(u8::from(self.terminated) | (u8::from(self.stop_time.is_some()) << 1));
        for x in [
            self.start_time,
            self.time,
            self.stop_time.unwrap_or(0.0),
            self.last_successful_time,
        ] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&(self.values.len() as u32).to_le_bytes());
        for v in &self.values {
            match v {
                Value::Real(x) => {
                    b.push(0);
                    b.extend_from_slice(&x.to_le_bytes());
                }
                Value::Integer(i) => {
                    b.push(1);
                    b.extend_from_slice(&i.to_le_bytes());
                }
                Value::Boolean(x) => {
                    b.push(2);
                    b.push(u8::from(*x));
                }
                Value::String(s) => {
                    b.push(3);
                    b.extend_from_slice(&(s.len() as u32).to_le_bytes());
                    b.extend_from_slice(s.as_bytes());
                }
            }
        }
        b.extend_from_slice(&(self.model_state.len() as u32).to_le_bytes());
        for x in &self.model_state {
            b.extend_from_slice(&x.to_le_bytes());
        }
        let total = (b.len() + CHECKSUM_LEN) as u64;
        b[12..20].copy_from_slice(&total.to_le_bytes());
        let sum = fnv1a_64(&b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Decodes and checks a blob against the model's GUID hash and the base types of its
    /// variable table. Never panics on any input.
    pub fn decode(
        bytes: &[u8],
        guid_hash: u64,
        types: &[BaseType],
    ) -> Result<Snapshot, SnapshotError> {
        if bytes.len() < HEADER_LEN + CHECKSUM_LEN {
            return Err(SnapshotError::Truncated(bytes.len()));
        }
        if &bytes[..8] != MAGIC {
            return Err(SnapshotError::BadMagic);
        }
        let mut r = Reader {
            bytes,
            pos: 8,
            end: bytes.len(),
        };
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(SnapshotError::UnsupportedVersion(version));
        }
        let recorded = r.u64()?;
        if recorded != bytes.len() as u64 {
            return Err(if recorded > bytes.len() as u64 {
                SnapshotError::Truncated(bytes.len())
            } else {
                SnapshotError::LengthMismatch {
                    recorded,
                    actual: bytes.len(),
                }
            });
        }
        let body_end = bytes.len() - CHECKSUM_LEN;
        let stored = u64::from_le_bytes(
            bytes[body_end..]
                .try_into()
                .map_err(|_| SnapshotError::Truncated(bytes.len()))?,
        );
        if fnv1a_64(&bytes[..body_end]) != stored {
            return Err(SnapshotError::BadChecksum);
        }
        r.end = body_end;
        if r.u64()? != guid_hash {
            return Err(SnapshotError::ForeignModel);
        }
        let state =
            State::from_code(r.u8()?).ok_or(SnapshotError::Malformed("unknown state code"))?;
        let flags = r.u8()?;
        if flags > 3 {
            return Err(SnapshotError::Malformed("unknown flag bits"));
        }
        let start_time = r.f64()?;
        let time = r.f64()?;
        let stop_time = r.f64()?;
        let last_successful_time = r.f64()?;
        let n = r.u32()? as usize;
        if n != types.len() {
            return Err(SnapshotError::Malformed(
                "variable count differs from the table",
            ));
        }
        let mut values = Vec::with_capacity(n);
        for ty in types {
            let tag = r.u8()?;
            let v = match (tag, ty) {
                (0, BaseType::Real) => Value::Real(r.f64()?),
                (1, BaseType::Integer) => Value::Integer(r.u32()? as i32),
                (2, BaseType::Boolean) => match r.u8()? {
                    0 => Value::Boolean(false),
                    1 => Value::Boolean(true),
                    _ => return Err(SnapshotError::Malformed("boolean not 0 or 1")),
                },
                (3, BaseType::String) => {
                    let len = r.u32()? as usize;
                    let raw = r.take(len)?;
                    let s = std::str::from_utf8(raw)
                        .map_err(|_| SnapshotError::Malformed("string is not UTF-8"))?;
                    Value::String(s.to_owned())
                }
                _ => {
                    return Err(SnapshotError::Malformed(
                        "variable type differs from the table",
                    ));
                }
            };
            values.push(v);
        }
        let m = r.u32()? as usize;
        if m > (r.end - r.pos) / 8 {
            return Err(SnapshotError::Malformed("model state longer than the blob"));
        }
        let mut model_state = Vec::with_capacity(m);
        for _ in 0..m {
            model_state.push(r.f64()?);
        }
        if r.pos != r.end {
            return Err(SnapshotError::Malformed("trailing bytes"));
        }
        Ok(Snapshot {
            state,
            terminated: flags & 1 != 0,
            start_time,
            time,
            stop_time: (flags & 2 != 0).then_some(stop_time),
            last_successful_time,
            values,
            model_state,
        })
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    end: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], SnapshotError> {
        if n > self.end - self.pos {
            return Err(SnapshotError::Malformed("field runs past the end"));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], SnapshotError> {
        let s = self.take(N)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, SnapshotError> {
        Ok(self.array::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32, SnapshotError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    fn u64(&mut self) -> Result<u64, SnapshotError> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    fn f64(&mut self) -> Result<f64, SnapshotError> {
        Ok(f64::from_le_bytes(self.array()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot {
        Snapshot {
            state: State::StepComplete,
            terminated: false,
            start_time: 0.0,
            time: 0.25,
            stop_time: Some(1.0),
            last_successful_time: 0.25,
            values: vec![
                Value::Real(-0.1),
                Value::Integer(-7),
                Value::Boolean(true),
                Value::String("1.9,5,0.3,0.2,0.4".into()),
            ],
            model_state: vec![1.0, f64::MIN_POSITIVE, -3.5],
        }
    }
    const TYPES: [BaseType; 4] = [
        BaseType::Real,
        BaseType::Integer,
        BaseType::Boolean,
        BaseType::String,
    ];

    #[test]
    fn round_trip_is_exact() {
        let s = sample();
        let b = s.encode(42);
        assert_eq!(Snapshot::decode(&b, 42, &TYPES).unwrap(), s);
        assert_eq!(
            b.len() as u64,
            u64::from_le_bytes(b[12..20].try_into().unwrap())
        );
    }

    #[test]
    fn every_truncation_and_every_bit_flip_is_rejected() {
        let b = sample().encode(42);
        for n in 0..b.len() {
            assert!(Snapshot::decode(&b[..n], 42, &TYPES).is_err(), "prefix {n}");
        }
        for i in 0..b.len() {
            for bit in 0..8 {
                let mut c = b.clone();
                c[i] ^= 1 << bit;
                assert!(
                    Snapshot::decode(&c, 42, &TYPES).is_err(),
                    "byte {i} bit {bit}"
                );
            }
        }
    }

    #[test]
    fn foreign_and_mismatched_blobs_are_rejected() {
        let b = sample().encode(42);
        assert_eq!(
            Snapshot::decode(&b, 43, &TYPES),
            Err(SnapshotError::ForeignModel)
        );
        assert!(matches!(
            Snapshot::decode(&b, 42, &TYPES[..3]),
            Err(SnapshotError::Malformed(_))
        ));
        let mut longer = b.clone();
        longer.push(0);
        assert!(Snapshot::decode(&longer, 42, &TYPES).is_err());
        assert!(Snapshot::decode(&[0u8; 1000], 42, &TYPES).is_err());
    }
}
