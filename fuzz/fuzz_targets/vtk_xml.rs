//! Fuzz the vtk xml reader: any bytes give Ok or Err, never a panic, also when the points are
//! turned into 2D or 3D particles with volumes from named arrays.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sphmoments::io::{VolumeSource, vtk_xml};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz");
    if let Ok(set) = vtk_xml::parse(data, path) {
        let _ = set.clone().into_particles::<2>(path, &VolumeSource::default());
        let _ = set.into_particles::<3>(path, &VolumeSource::default());
    }
});
