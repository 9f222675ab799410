//! Point-list parsing and the exact certificate over the demo region: any
//! bytes; `certify` must answer without panicking, agree with the decision
//! alone, and give a witness only when not certified.
#![no_main]

use cofre::barrier::region::Region;
use cofre::geometry::Point;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(points) = cofre::plan::input::parse_json::<Vec<[f64; 2]>>(text) else {
        return;
    };
    if points.len() > 400 {
        return;
    }
    let disks: Vec<Point> = points.iter().map(|p| Point::new(p[0], p[1])).collect();
    let region = Region::new(1000.0, 1000.0);
    for r in [180.0, 37.5] {
        let Ok(c) = cofre::barrier::certificate::certify(&region, &disks, r) else {
            return;
        };
        let decided = cofre::barrier::certificate::is_certified(&region, &disks, r).unwrap();
        assert_eq!(c.certified, decided);
        assert!(!(c.certified && c.witness.is_some()));
    }
});
