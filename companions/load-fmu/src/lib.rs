//! `binaries/linux64/Load.so`: the FMI 2.0 co-simulation exports of [`load::Load`].

fmi_glue::export_fmi2!(load::Load);
