//! `cofre generate`: a random scenario from a seed.

use super::*;

/// Runs the command.
pub(super) fn run(console: &Console, c: &GenerateConfig) -> Result<Outcome> {
    let (params, geojson, output) = (&c.params, c.geojson, c.output.as_deref());
    let mut outputs = Outputs::new(&[]);
    let id = reserve(&mut outputs, output)?;
    let scenario = cofre::plan::generate::generate(params).map_err(|e| anyhow!(explain(&e)))?;
    let text = match geojson {
        None => scenario.to_json() + "\n",
        Some(corner) => {
            // The box's corner at --origin; the frame at the box's
            // centre, so that it reaches MAX_RADIUS in every direction.
            let centre = corner.to_geodetic(cofre::geometry::Point::new(
                params.width / 2.0,
                params.height / 2.0,
            ));
            let half = params.width.hypot(params.height) / 2.0;
            if half > cofre::geometry::frame::MAX_RADIUS {
                bail!(
                    "--width/--height: a {} × {} m box reaches {half:.0} m from its centre; --geojson scenarios stay within {} m of their frame's origin",
                    params.width,
                    params.height,
                    cofre::geometry::frame::MAX_RADIUS
                );
            }
            let frame = cofre::geometry::frame::GeoFrame::new(centre.0, centre.1, 0.0)?;
            let shift = frame.to_local(corner.longitude, corner.latitude);
            let mut file = scenario.file().clone();
            file.translate(shift);
            file.frame = Some(frame);
            cofre::plan::scenario::geojson::scenario_to_geojson(&file)
                .expect("the scenario has a frame")
        }
    };
    deliver(console, &mut outputs, id, text)?;
    outputs.commit()?;
    Ok(Outcome::Success)
}

/// A generation error with the flag that sets what it is about.
fn explain(e: &cofre::plan::generate::GenerateError) -> String {
    use cofre::plan::generate::GenerateError;
    let flag = |field: &str| match field {
        "region.width" => Some("--width"),
        "region.height" => Some("--height"),
        "sensing_range" => Some("--range"),
        "safety_distance" => Some("--safety-distance"),
        "speed" => Some("--speed"),
        "uavs" => Some("--uavs"),
        _ => None,
    };
    match e {
        GenerateError::Invalid(invalidity) => match invalidity.field().as_deref().and_then(flag) {
            Some(flag) => format!("{flag}: {invalidity}"),
            None => invalidity.to_string(),
        },
        GenerateError::CannotFit { uavs, .. } => format!("--uavs {uavs}: {e}"),
        _ => e.to_string(),
    }
}
