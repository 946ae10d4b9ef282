//! Linear and second-order wave theory, spectra, synthesis and paddle signals.
