//! `binaries/linux64/DcMotor.so`: the FMI 2.0 co-simulation exports of [`dc_motor::DcMotor`].

fmi_glue::export_fmi2!(dc_motor::DcMotor);
