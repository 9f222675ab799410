//! Skybrush Studio's zipped CSV: one `UAV.csv` per UAV in one `.zip`, as
//! *Formations → Generate markers → From zipped CSV files* imports it.
//!
//! ```text
//! Time_msec,x,y,z
//! 0.000,120.5000,-410.2500,40.0000
//! 2500.000,132.1000,-396.7000,40.0000
//! ```
//! Facts from Skybrush Studio for Blender
//! (`add_markers_from_zipped_csv.py`): the drone's name is the entry's
//! file stem, the first row is skipped as a header when its first cell
//! starts with `Time_msec`, time is in milliseconds, `x, y, z` in metres,
//! colours optional. Studio aligns each drone's keyframes to *its own*
//! first time stamp, so every file starts at 0.
//!
//! `x` is east and `y` north of the plan's origin (Skybrush's show frame
//! has `x` to the front and `y` to the left: set the show's orientation
//! so that front is east, or rotate in Studio); `z` is the formation
//! altitude, plus the layer's height while a move is off the plane. Rows: 0, the departure, the
//! arrival, the end of the longest flight, and samples at `--rate` per
//! second while the UAV flies; between rows the UAV moves in a straight
//! line at constant speed, exactly as the plan has it. Entries are
//! stored uncompressed with a fixed date (1980-01-01), so the same plan
//! gives the same bytes.

use super::{ExportError, ExportOptions, MAX_SAMPLES, file_stems};
use crate::plan::Plan;

/// The times a move is sampled at, seconds: 0, the departure, every
/// `1/rate` while it flies, the arrival and `end` (a layered move's
/// breakpoints are added by [`write()`]).
///
/// # Examples
/// ```
/// use cofre::output::export::skybrush::sample_times;
/// assert_eq!(sample_times(1.0, 2.0, 2.0, 5.0), [0.0, 1.0, 1.5, 2.0, 5.0]);
/// ```
pub fn sample_times(depart: f64, arrive: f64, rate: f64, end: f64) -> Vec<f64> {
    let mut times = vec![0.0];
    let mut push = |t: f64| {
        if t > *times.last().expect("not empty") {
            times.push(t);
        }
    };
    push(depart);
    let step = 1.0 / rate;
    let mut k = (depart * rate).floor() + 1.0;
    while k * step < arrive {
        push(k * step);
        k += 1.0;
    }
    push(arrive);
    push(end);
    times
}

/// How many rows the export would write.
fn row_count(plan: &Plan, rate: f64) -> usize {
    plan.moves
        .iter()
        .map(|m| (((m.arrive - m.depart) * rate).ceil() as usize).saturating_add(5))
        .fold(0usize, usize::saturating_add)
}

/// The zip archive's bytes.
///
/// # Errors
/// [`ExportError::TooManySamples`] above [`MAX_SAMPLES`] rows.
pub fn write(plan: &Plan, options: &ExportOptions) -> Result<Vec<u8>, ExportError> {
    let rows = row_count(plan, options.rate);
    if rows > MAX_SAMPLES {
        return Err(ExportError::TooManySamples(rows));
    }
    let end = plan.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
    let ids: Vec<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let stems = file_stems(&ids);
    let mut files = Vec::with_capacity(stems.len());
    let z = options.altitude;
    for (m, stem) in plan.moves.iter().zip(&stems) {
        let trajectory = m.trajectory();
        let mut times = sample_times(m.depart, m.arrive, options.rate, end);
        if trajectory.climb > 0.0 {
            // The top of the climb and of the descent.
            times.extend([m.depart + trajectory.climb, m.arrive - trajectory.climb]);
            times.sort_by(f64::total_cmp);
            times.dedup();
        }
        let mut csv = String::from("Time_msec,x,y,z\n");
        for t in times {
            let p = trajectory.at(t);
            let h = z + trajectory.height(t);
            csv.push_str(&format!("{:.3},{:.4},{:.4},{h:.4}\n", t * 1000.0, p.x, p.y));
        }
        files.push((format!("{stem}.csv"), csv));
    }
    pack(&files)
}

/// The files, stored uncompressed with a fixed date in one zip archive.
#[cfg(feature = "zip")]
fn pack(files: &[(String, String)]) -> Result<Vec<u8>, ExportError> {
    use std::io::Write;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let entry = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, text) in files {
        zip.start_file(name.as_str(), entry)
            .and_then(|()| zip.write_all(text.as_bytes()).map_err(Into::into))
            .expect("writing to memory");
    }
    Ok(zip.finish().expect("writing to memory").into_inner())
}

/// Without the `zip` feature there is no archive to write.
#[cfg(not(feature = "zip"))]
fn pack(_files: &[(String, String)]) -> Result<Vec<u8>, ExportError> {
    Err(ExportError::Unavailable("skybrush", "zip"))
}
