//! Serialized states written by earlier builds (`tests/fixtures/snapshots/`, see its README):
//! each is either restored and continued exactly as the writing build continued it, or refused
//! with a message naming the writer and this FMU. Never misread.

#[path = "shipped/mod.rs"]
mod shipped;
#[path = "../fmi-glue/tests/support/mod.rs"]
mod support;

use std::path::Path;

use fmi_glue::hash::fnv1a_64;
use fmi_glue::snapshot::{ModelIdentity, Snapshot, SnapshotError};
use fmi_glue::{Model, guid};
use pitted_gear_pair::fmu::{GearFmu, vr};
use support::host::{Api, ERROR, OK, Slave};

fn api() -> Api {
    shipped::api_or_shipped(api_in_process!(pitted_gear_pair::fmu))
}

fn fixture(name: &str) -> Vec<u8> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/snapshots")
        .join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn types() -> Vec<fmi_glue::BaseType> {
    GearFmu::variables()
        .iter()
        .map(|v| v.access.base_type())
        .collect()
}

fn outputs() -> [u32; 5] {
    [
        "pinion.phi",
        "pinion.w",
        "pinion.y",
        "sensor.a_y",
        "mesh.force",
    ]
    .map(vr)
}
const H: f64 = 1.0 / 51_200.0;

/// Earlier variable tables: the release before `pitting.level` became an Integer and the last
/// format-1 build before the geometry parameters (profile shift, tip alteration, centre
/// distance) were appended (snapshot format 1, which records no version), and the format-2
/// build that appended them, before the dedendum coefficients were. Each is refused, naming
/// its writer as far as the blob records it (format 1: the GUID hash; format 2: version and
/// GUID too) and this FMU's version and GUID, and the refusing instance keeps its own state.
#[test]
fn previous_tables_blobs_are_refused_naming_both_versions() {
    const FORMAT_1: &str = "snapshot format 1, which records no model version";
    for (file, old_guid, writer) in [
        (
            "state-b81a08a-severe-t0.01.bin",
            "{93ad1c68-fb53-4be4-bcfb-422079f05531}",
            FORMAT_1,
        ),
        (
            "state-5f339f6-severe-t0.01.bin",
            "{b732d2a5-78e9-aa9e-533e-65bcf4e6bc26}",
            FORMAT_1,
        ),
        (
            "state-geometry-shift-severe-t0.01.bin",
            "{dd16042b-2502-003b-9bc4-d5896fd2d629}",
            "PittedGearPair 0.1.0 (GUID {dd16042b-2502-003b-9bc4-d5896fd2d629})",
        ),
    ] {
        refused(&fixture(file), old_guid, writer);
    }
}

fn refused(blob: &[u8], old_guid: &str, writer: &str) {
    assert_ne!(
        guid::<GearFmu>(),
        old_guid,
        "the table has not changed since"
    );
    let old_hash = format!("{:#018x}", fnv1a_64(old_guid.as_bytes()));
    let this = ModelIdentity::of::<GearFmu>();

    let err = Snapshot::decode(blob, &this, &types()).unwrap_err();
    assert!(matches!(err, SnapshotError::ForeignModel { .. }), "{err:?}");

    let s = Slave::new(api(), &guid::<GearFmu>(), false);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, H), OK);
    let before: Vec<u64> = s.reals(&outputs()).iter().map(|x| x.to_bits()).collect();
    assert_eq!(s.restore(blob), ERROR);
    let log: Vec<String> = s.sink.take().into_iter().map(|l| l.message).collect();
    let message = log
        .iter()
        .find(|m| m.contains("serialized state"))
        .unwrap_or_else(|| panic!("no refusal logged: {log:?}"));
    for part in [
        old_hash.as_str(),
        writer,
        &format!("this FMU is PittedGearPair {}", GearFmu::VERSION),
        &this.guid,
    ] {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
    let after: Vec<u64> = s.reals(&outputs()).iter().map(|x| x.to_bits()).collect();
    assert_eq!(before, after, "a refused blob changed the instance");
}

/// What the writing builds' outputs were after ten more steps from the blob (their logs; the
/// README lists them): the same for all four, as the physics of the default pair did not
/// change between them.
const NEXT_OUTPUTS: [f64; 5] = [
    1.92176759617934,
    188.43117969485823,
    -9.847758687017617e-7,
    55.14797056468145,
    663.7268895013269,
];

/// Ten steps from t = 512 h, as the writing build took them; the outputs.
fn continue_from(s: &Slave) -> Vec<u64> {
    for k in 512..522 {
        assert_eq!(s.step(f64::from(k) * H, H), OK, "step {k}");
    }
    s.reals(&outputs()).iter().map(|x| x.to_bits()).collect()
}

/// The build that appended the dedendum coefficients (the same variable table, so the same
/// GUID, snapshot format 2): restored and continued bit for bit as that build (and the builds
/// before it) continued, and as this build continues an uninterrupted run.
#[test]
fn blob_of_this_table_restores_and_continues_identically() {
    let blob = fixture("state-geometry-root-severe-t0.01.bin");
    assert_eq!(u32::from_le_bytes(blob[8..12].try_into().unwrap()), 2);
    let restored = Slave::new(api(), &guid::<GearFmu>(), false);
    assert_eq!(restored.restore(&blob), OK, "{:?}", restored.sink.take());
    assert_eq!(restored.integer(vr("pitting.level")), 3);
    assert_eq!(
        restored.last_successful_time().to_bits(),
        (512.0 * H).to_bits()
    );
    let after_restore = continue_from(&restored);
    let recorded: Vec<u64> = NEXT_OUTPUTS.iter().map(|x| x.to_bits()).collect();
    assert_eq!(after_restore, recorded, "differs from the writing build");

    let direct = Slave::new(api(), &guid::<GearFmu>(), false);
    assert_eq!(direct.set_integer(vr("pitting.level"), 3), OK);
    assert_eq!(direct.initialize(), OK);
    for k in 0..512 {
        assert_eq!(direct.step(f64::from(k) * H, H), OK);
    }
    assert_eq!(
        continue_from(&direct),
        recorded,
        "differs from an uninterrupted run"
    );
    // Re-serialized, the state is in the current format and restores the same way.
    let again = Slave::new(api(), &guid::<GearFmu>(), false);
    let v2 = {
        let s = Slave::new(api(), &guid::<GearFmu>(), false);
        assert_eq!(s.restore(&blob), OK);
        s.serialize()
    };
    assert_eq!(
        u32::from_le_bytes(v2[8..12].try_into().unwrap()),
        fmi_glue::snapshot::FORMAT_VERSION
    );
    assert_eq!(again.restore(&v2), OK);
    assert_eq!(continue_from(&again), recorded);
}
