//! Fuzz the CSV particle reader: any bytes give Ok or Err, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sphmoments::io::csv;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let _ = csv::read_particles_from::<2>(data, Path::new("fuzz"));
    let _ = csv::read_particles_from::<3>(data, Path::new("fuzz"));
});
