//! FMI 2.0 binding of the gear model (filled in by the FMU issue).
