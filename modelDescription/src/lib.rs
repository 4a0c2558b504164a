//! Typed FMI 2.0 model description (filled in by the FMU issue).
