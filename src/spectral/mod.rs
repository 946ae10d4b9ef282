//! FFT analysis of uniformly sampled records.
