//! FMU packager (filled in by the FMU issue).
fn main() -> anyhow::Result<()> {
    anyhow::bail!("fmu-build: packaging is not implemented yet")
}
