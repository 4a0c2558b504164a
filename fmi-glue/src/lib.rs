//! Generic FMI 2.0 co-simulation glue (filled in by the FMU issue).
