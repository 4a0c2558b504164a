//! Hand-written FNV-1a hashes: the GUID (128-bit) and the snapshot checksum (64-bit). Both
//! are stable across platforms and Rust versions, unlike `std`'s hasher.

use crate::model::Model;
use crate::variable::{Access, Value};

/// FNV-1a, 64-bit.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// FNV-1a, 128-bit.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    for &b in bytes {
        h ^= u128::from(b);
        h = h.wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
    }
    h
}

/// The text the GUID is hashed from: identity, version and every attribute of every variable
/// that a host could rely on (names, value references, types, causality, variability, initial,
/// units, bounds, start values of the default instance).
pub fn guid_source<M: Model>() -> String {
    let mut s = format!(
        "{}\n{}\n{}\n",
        M::MODEL_IDENTIFIER,
        M::MODEL_NAME,
        M::VERSION
    );
    let defaults = M::default();
    for (vr, v) in M::variables().iter().enumerate() {
        let start = if v.has_start() {
            match v.value(&defaults) {
                Value::Real(x) => format!("{:016x}", x.to_bits()),
                Value::Integer(i) => i.to_string(),
                Value::Boolean(b) => b.to_string(),
                Value::String(t) => format!("{t:?}"),
            }
        } else {
            String::new()
        };
        let enum_ty = match v.access {
            Access::Enumeration { ty, .. } => ty.name,
            _ => "",
        };
        s.push_str(&format!(
            "{vr}|{}|{}{enum_ty}|{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{start}\n",
            v.name,
            v.access.element_name(),
            v.causality.as_str(),
            v.variability.as_str(),
            v.effective_initial().map(|i| i.as_str()),
            v.unit,
            v.display_unit,
            v.min.map(f64::to_bits),
            v.max.map(f64::to_bits),
        ));
    }
    s
}

/// The model's GUID, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`, derived deterministically from
/// [`guid_source`]: any change to the table or the version gives a new GUID, so a host never
/// pairs a model description with a binary of a different table.
pub fn guid<M: Model>() -> String {
    let h = fnv1a_128(guid_source::<M>().as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_known_answers() {
        // Published FNV-1a test vectors (empty string and "a").
        assert_eq!(fnv1a_64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a_128(b""), 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964);
    }
}
