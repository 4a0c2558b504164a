//! `cargo run --release -p drivetrain-ssp`: packs `target/fmu/DcMotor.fmu`,
//! `target/fmu/Load.fmu` (and the gear pair's `PittedGearPair.fmu`, with the same packager
//! as `fmu-build`), then `target/fmu/Drivetrain.ssp` holding all three.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use fmi_glue::Model;
use fmu_build::{Package, package, write_zip};

fn pack<M: Model>(
    cargo_package: &str,
    lib_name: &str,
    target_dir: &Path,
) -> anyhow::Result<PathBuf> {
    let path = package::<M>(&Package {
        cargo_package: cargo_package.into(),
        lib_name: lib_name.into(),
        packer_package: env!("CARGO_PKG_NAME").into(),
        target_dir: target_dir.to_path_buf(),
        skip_build: false,
    })
    .with_context(|| format!("packing {}", M::MODEL_IDENTIFIER))?;
    println!("{}", path.display());
    Ok(path)
}

fn main() -> anyhow::Result<()> {
    if let Some(bad) = std::env::args().nth(1) {
        anyhow::bail!("unknown argument {bad}; drivetrain-ssp takes none");
    }
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .context("drivetrain-ssp lives in <workspace>/companions/")?
        .to_path_buf();
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target"));
    let fmus = [
        pack::<pitted_gear_pair::fmu::GearFmu>(
            "pitted-gear-pair",
            "pitted_gear_pair",
            &target_dir,
        )?,
        pack::<dc_motor::DcMotor>("dc-motor-fmu", "dc_motor_fmu", &target_dir)?,
        pack::<load::Load>("load-fmu", "load_fmu", &target_dir)?,
    ];
    let mut bytes = BTreeMap::new();
    for path in &fmus {
        let name = path
            .file_name()
            .context("FMU path has a file name")?
            .to_string_lossy()
            .into_owned();
        bytes.insert(
            name,
            std::fs::read(path).with_context(|| format!("reading {}", path.display()))?,
        );
    }
    let entries = drivetrain_ssp::ssp_entries(bytes)?;
    let ssp = target_dir.join("fmu").join("Drivetrain.ssp");
    let file =
        std::fs::File::create(&ssp).with_context(|| format!("creating {}", ssp.display()))?;
    write_zip(file, &entries)?;
    println!("{}", ssp.display());
    Ok(())
}
