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

use super::{ExportError, ExportOptions, MAX_SAMPLES, WriteSeek};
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

/// Refuses an export of more than [`MAX_SAMPLES`] rows, before anything
/// is written.
///
/// # Errors
/// [`ExportError::TooManySamples`].
pub fn check(plan: &Plan, options: &ExportOptions) -> Result<(), ExportError> {
    let rows = row_count(plan, options.rate);
    if rows > MAX_SAMPLES {
        return Err(ExportError::TooManySamples(rows));
    }
    Ok(())
}

/// The zip archive's bytes ([`write_to`] into memory).
///
/// # Errors
/// [`ExportError::TooManySamples`] above [`MAX_SAMPLES`] rows.
///
/// # Examples
/// ```
/// use cofre::output::export::{ExportOptions, skybrush};
/// # use cofre::{Scenario, Solver, Timing, Uav, Planner};
/// # let uavs = vec![Uav::new("u1", 50.0, 90.0), Uav::new("u2", 10.0, 50.0),
/// #     Uav::new("u3", 50.0, 10.0), Uav::new("u4", 90.0, 50.0)];
/// # let plan = Planner::new(&Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap()).solver(Solver::Optimal).timing(Timing::SameSpeed).plan().unwrap().plan;
/// let zip = skybrush::write(&plan, &ExportOptions::of(&plan)).unwrap();
/// assert_eq!(&zip[..2], b"PK");
/// ```
pub fn write(plan: &Plan, options: &ExportOptions) -> Result<Vec<u8>, ExportError> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    write_to(plan, options, &mut bytes)?;
    Ok(bytes.into_inner())
}

/// Writes the zip archive into `sink`, one UAV's CSV at a time, each row
/// as it is sampled (memory: a write buffer, whatever the rate).
///
/// # Errors
/// [`ExportError::TooManySamples`] above [`MAX_SAMPLES`] rows (before
/// anything is written), [`ExportError::Write`] when `sink` fails.
pub fn write_to(
    plan: &Plan,
    options: &ExportOptions,
    sink: &mut dyn WriteSeek,
) -> Result<(), ExportError> {
    check(plan, options)?;
    archive(plan, options, sink)
}

#[cfg(feature = "zip")]
fn archive(
    plan: &Plan,
    options: &ExportOptions,
    sink: &mut dyn WriteSeek,
) -> Result<(), ExportError> {
    use std::io::Write;
    let failed = |e: &dyn std::fmt::Display| ExportError::Write {
        file: "skybrush.zip".into(),
        message: e.to_string(),
    };
    let end = plan.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
    let ids: Vec<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let stems = super::file_stems(&ids);
    let z = options.altitude;
    let failure = std::cell::RefCell::new(None);
    let quiet = Quiet {
        at: sink.stream_position().unwrap_or(0),
        len: 0,
        inner: sink,
        failure: &failure,
    };
    let mut zip = zip::ZipWriter::new(std::io::BufWriter::with_capacity(1 << 16, quiet));
    let entry = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644)
        // Entries above 4 GiB need ZIP64 sizes, written only when asked.
        .large_file(false);
    let mut row = String::with_capacity(64);
    let mut entries = || -> Result<(), ExportError> {
        for (m, stem) in plan.moves.iter().zip(&stems) {
            let trajectory = m.trajectory();
            let mut times = sample_times(m.depart, m.arrive, options.rate, end);
            if trajectory.climb > 0.0 {
                // The top of the climb and of the descent.
                times.extend([m.depart + trajectory.climb, m.arrive - trajectory.climb]);
                times.sort_by(f64::total_cmp);
                times.dedup();
            }
            zip.start_file(format!("{stem}.csv"), entry)
                .map_err(|e| failed(&e))?;
            zip.write_all(b"Time_msec,x,y,z\n")
                .map_err(|e| failed(&e))?;
            for t in times {
                let p = trajectory.at(t);
                let h = z + trajectory.height(t);
                row.clear();
                std::fmt::Write::write_fmt(
                    &mut row,
                    format_args!("{:.3},{:.4},{:.4},{h:.4}\n", t * 1000.0, p.x, p.y),
                )
                .expect("writing to a string");
                zip.write_all(row.as_bytes()).map_err(|e| failed(&e))?;
            }
        }
        Ok(())
    };
    let written = entries();
    let finished = zip.finish().map_err(|e| failed(&e));
    let flushed = finished.and_then(|mut b| b.flush().map_err(|e| failed(&e)));
    // The sink's first failure, if any, is the one to report.
    match failure.take() {
        Some(e) => Err(failed(&e)),
        None => written.and(flushed),
    }
}

/// A writer that passes everything to `inner` until it first fails, then
/// keeps that error aside and takes every later write and seek without
/// complaint, as a sink of nothing would: a zip writer that met an error
/// then finishes quietly (dropped unfinished, it would print its own
/// complaint), and the error is reported once.
#[cfg(feature = "zip")]
struct Quiet<'a> {
    inner: &'a mut dyn WriteSeek,
    failure: &'a std::cell::RefCell<Option<std::io::Error>>,
    at: u64,
    len: u64,
}

#[cfg(feature = "zip")]
impl std::io::Write for Quiet<'_> {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        if self.failure.borrow().is_none()
            && let Err(e) = self.inner.write_all(b)
        {
            *self.failure.borrow_mut() = Some(e);
        }
        self.at += b.len() as u64;
        self.len = self.len.max(self.at);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        if self.failure.borrow().is_none()
            && let Err(e) = self.inner.flush()
        {
            *self.failure.borrow_mut() = Some(e);
        }
        Ok(())
    }
}

#[cfg(feature = "zip")]
impl std::io::Seek for Quiet<'_> {
    fn seek(&mut self, to: std::io::SeekFrom) -> std::io::Result<u64> {
        if self.failure.borrow().is_none() {
            match self.inner.seek(to) {
                Ok(at) => {
                    self.at = at;
                    return Ok(at);
                }
                Err(e) => *self.failure.borrow_mut() = Some(e),
            }
        }
        self.at = match to {
            std::io::SeekFrom::Start(n) => n,
            std::io::SeekFrom::End(d) => self.len.saturating_add_signed(d),
            std::io::SeekFrom::Current(d) => self.at.saturating_add_signed(d),
        };
        Ok(self.at)
    }
}

/// Without the `zip` feature there is no archive to write.
#[cfg(not(feature = "zip"))]
fn archive(_: &Plan, _: &ExportOptions, _: &mut dyn WriteSeek) -> Result<(), ExportError> {
    Err(ExportError::Unavailable("skybrush", "zip"))
}
