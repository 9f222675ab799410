//! MAVLink's plain-text mission format, `QGC WPL 110`.
//!
//! ```text
//! QGC WPL 110
//! 0→1→0→16→0→0→0→0→48.302→1.618→0→1
//! 1→0→3→22→0→0→0→nan→48.302→1.618→40→1
//! ```
//! (`→` is a TAB.)
//! One header line, then one line per item of twelve TAB-separated fields:
//! index, current, frame, command, param1–4, latitude, longitude,
//! altitude, autocontinue. Row 0 is home (frame 0, altitude above mean
//! sea level: the frame's height), as QGroundControl and Mission Planner
//! write it. Lines end in `\n` alone (MAVSDK's reader refuses `\r`), with
//! no blank line at the end (QGroundControl's reader refuses one).
//! Latitude and longitude carry nine decimals (0.1 mm); NaN is `nan`, as
//! pymavlink writes it.

use super::mission::{FRAME_GLOBAL, Mission, NAV_WAYPOINT};

fn number(v: Option<f64>, decimals: usize) -> String {
    match v {
        Some(x) if x.is_finite() => {
            let s = format!("{x:.decimals$}");
            // Trim "1.500000" to "1.5", keep at least one digit.
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            }
        }
        _ => "nan".into(),
    }
}

/// The mission as `QGC WPL 110` text.
///
/// # Examples
/// ```
/// use cofre::output::export::mission::{Item, Mission, NAV_WAYPOINT};
/// use cofre::output::export::wpl::write;
/// let m = Mission { uav: "u1".into(), home: [48.3, 1.6, 0.0], speed: 10.0,
///     items: vec![Item { command: NAV_WAYPOINT, frame: 3,
///         params: [Some(0.0), Some(0.0), Some(0.0), None, Some(48.31), Some(1.61), Some(40.0)] }],
///     fence: vec![] };
/// let text = String::from_utf8(write(&m)).unwrap();
/// let lines: Vec<&str> = text.lines().collect();
/// assert_eq!(lines[0], "QGC WPL 110");
/// assert_eq!(lines[2].split('\t').count(), 12);
/// assert_eq!(lines[2], "1\t0\t3\t16\t0\t0\t0\tnan\t48.31\t1.61\t40\t1");
/// ```
pub fn write(mission: &Mission) -> Vec<u8> {
    let mut text = String::from("QGC WPL 110\n");
    let [lat, lon, alt] = mission.home;
    let home = [
        Some(0.0),
        Some(0.0),
        Some(0.0),
        Some(0.0),
        Some(lat),
        Some(lon),
        Some(alt),
    ];
    let rows = std::iter::once((FRAME_GLOBAL, NAV_WAYPOINT, home)).chain(
        mission
            .items
            .iter()
            .map(|item| (item.frame, item.command, item.params)),
    );
    for (index, (frame, command, params)) in rows.enumerate() {
        let current = u8::from(index == 0);
        let fields: Vec<String> = params
            .iter()
            .enumerate()
            .map(|(k, &v)| number(v, if k == 4 || k == 5 { 9 } else { 6 }))
            .collect();
        text.push_str(&format!(
            "{index}\t{current}\t{frame}\t{command}\t{}\t1\n",
            fields.join("\t")
        ));
    }
    text.into_bytes()
}
