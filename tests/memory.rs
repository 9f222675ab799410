//! Memory, measured by a counting allocator (its own test binary, so that
//! no other test allocates while it measures): a GeoJSON scenario takes at
//! most twice the peak memory of the same fleet in JSON, from reading the
//! text to the validated scenario (it took about 6× before, the whole
//! FeatureCollection and a JSON tree of the fleet built at once).

use cofre::geometry::frame::GeoFrame;
use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::scenario::geojson::{scenario_from_geojson, scenario_to_geojson};
use cofre::plan::scenario::{Scenario, ScenarioFile};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Relaxed) + layout.size();
            PEAK.fetch_max(now, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        IN_USE.fetch_sub(layout.size(), Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// One test at a time (the tests of a binary run on threads, and the
/// counts are the whole process's).
static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The peak bytes in use while `work` runs, above those in use before.
fn peak_of<T>(work: impl FnOnce() -> T) -> (T, usize) {
    let before = IN_USE.load(Relaxed);
    PEAK.store(before, Relaxed);
    let out = work();
    (out, PEAK.load(Relaxed) - before)
}

#[test]
fn a_geojson_fleet_takes_at_most_twice_the_memory_of_json() {
    let _one = ONE.lock().unwrap_or_else(|e| e.into_inner());
    let params = GenerateParams {
        width: 8000.0,
        height: 8000.0,
        sensing_range: 20.0,
        uavs: Some(40_000),
        seed: 3,
        safety_distance: 3.0,
        speed: 10.0,
        shape: Default::default(),
        layout: Default::default(),
    };
    let scenario = generate(&params).unwrap();
    let json = scenario.to_json();
    let mut file = scenario.file().clone();
    file.frame = Some(GeoFrame::new(8.5, 47.4, 0.0).unwrap());
    file.translate(cofre::geometry::Point::new(-4000.0, -4000.0));
    let geojson = scenario_to_geojson(&file).unwrap();
    drop((scenario, file));

    // Each as the binary reads it: the text, then the scenario.
    let (a, from_json) = peak_of(|| {
        let text = json.clone();
        Scenario::new(ScenarioFile::from_json(&text).unwrap()).unwrap()
    });
    let (b, from_geojson) = peak_of(|| {
        let text = geojson.clone();
        Scenario::new(scenario_from_geojson(&text).unwrap().scenario).unwrap()
    });
    assert_eq!(a.uavs().len(), 40_000);
    assert_eq!(b.uavs().len(), 40_000);
    let ratio = from_geojson as f64 / from_json as f64;
    eprintln!("GeoJSON {from_geojson} B, JSON {from_json} B: {ratio:.2}×");
    assert!(
        ratio <= 2.0,
        "GeoJSON {from_geojson} B against JSON {from_json} B: {ratio:.2}×"
    );
}

/// A writer that keeps nothing: it counts the bytes and follows seeks.
#[derive(Default)]
struct Nowhere {
    at: u64,
    len: u64,
}

impl std::io::Write for Nowhere {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.at += b.len() as u64;
        self.len = self.len.max(self.at);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for Nowhere {
    fn seek(&mut self, to: std::io::SeekFrom) -> std::io::Result<u64> {
        self.at = match to {
            std::io::SeekFrom::Start(n) => n,
            std::io::SeekFrom::End(d) => self.len.saturating_add_signed(d),
            std::io::SeekFrom::Current(d) => self.at.saturating_add_signed(d),
        };
        Ok(self.at)
    }
}

/// A sink that sends every file [`Nowhere`], adding up their sizes.
#[derive(Default)]
struct Counted(u64);

impl cofre::output::export::Sink for Counted {
    fn file(
        &mut self,
        _: &str,
        write: &mut dyn FnMut(
            &mut dyn cofre::output::export::WriteSeek,
        ) -> Result<(), cofre::output::export::ExportError>,
    ) -> Result<(), cofre::output::export::ExportError> {
        let mut w = Nowhere::default();
        write(&mut w)?;
        self.0 += w.len;
        Ok(())
    }
}

/// The Skybrush archive streams: a 15 MB show sampled 25 times a second
/// is written with under 2 MB in use (0.5 MB measured; the whole archive,
/// and every CSV besides, sat in memory before: 1.2 GB for a 600 MB
/// archive).
#[test]
fn a_skybrush_export_streams() {
    let _one = ONE.lock().unwrap_or_else(|e| e.into_inner());
    use cofre::output::export::{ExportOptions, Format, export_to};
    use cofre::{Planner, Solver, Timing};
    let scenario = scenario_from_geojson(include_str!("../data/field.geojson")).unwrap();
    let scenario = Scenario::new(scenario.scenario).unwrap();
    let plan = Planner::new(&scenario)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    let options = ExportOptions {
        rate: 25.0,
        ..ExportOptions::of(&plan)
    };
    let (sink, peak) = peak_of(|| {
        let mut sink = Counted::default();
        export_to(&plan, Format::Skybrush, &options, &mut sink).unwrap();
        sink
    });
    eprintln!("{} bytes written, {peak} B peak", sink.0);
    assert!(sink.0 > 12_000_000, "{} bytes", sink.0);
    assert!(peak < 2_000_000, "{peak} B in use for {} B written", sink.0);
}
