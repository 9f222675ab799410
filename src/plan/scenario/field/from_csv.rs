//! A CSV of UAV positions (`id,lon,lat`, as fleet tools export them) as
//! GeoJSON point features (see [`super`] for the columns).

use super::{FieldError, Labelled, short, short_message, typed_value};
use geojson::{Feature, Geometry, GeometryValue, JsonObject, JsonValue};

/// The column names each field may have, in lower case.
const LONGITUDE: [&str; 4] = ["lon", "longitude", "lng", "x"];
const LATITUDE: [&str; 3] = ["lat", "latitude", "y"];
const OPTIONAL: [&str; 4] = ["altitude", "speed", "sensing_range", "role"];

/// The rows of a CSV fleet, named `{shown} line {n}`.
pub(super) fn features(shown: &str, text: &str) -> Result<Vec<Labelled>, FieldError> {
    let fail = |message: String| FieldError::Malformed {
        path: shown.to_string(),
        message,
    };
    let header = text.lines().next().unwrap_or_default();
    let delimiter = [b',', b';', b'\t']
        .into_iter()
        .find(|d| header.as_bytes().contains(d))
        .unwrap_or(b',');
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let names: Vec<String> = reader
        .headers()
        .map_err(|e| fail(format!("line 1: {}", short_message(&e.to_string()))))?
        .iter()
        .map(str::to_ascii_lowercase)
        .collect();
    // The one column of each field (two columns for one field would leave
    // one of them unread).
    let column = |field: &str, accepted: &[&str]| -> Result<Option<usize>, FieldError> {
        let found: Vec<usize> = (0..names.len())
            .filter(|&k| accepted.contains(&names[k].as_str()))
            .collect();
        match found.as_slice() {
            [] => Ok(None),
            [k] => Ok(Some(*k)),
            [a, b, ..] => Err(fail(format!(
                "line 1: columns `{}` and `{}` both give the {field}",
                short(&names[*a]),
                short(&names[*b])
            ))),
        }
    };
    let needed = |field: &str, accepted: &[&str]| -> Result<usize, FieldError> {
        column(field, accepted)?.ok_or_else(|| {
            fail(format!(
                "line 1: no column for the {field} (name one {}); the header is {}",
                accepted
                    .iter()
                    .map(|a| format!("`{a}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                short(header)
            ))
        })
    };
    let id = needed("id", &["id"])?;
    let lon = needed("longitude", &LONGITUDE)?;
    let lat = needed("latitude", &LATITUDE)?;
    let optional: Vec<(&str, usize)> = OPTIONAL
        .iter()
        .map(|&name| Ok(column(name, &[name])?.map(|k| (name, k))))
        .collect::<Result<Vec<_>, FieldError>>()?
        .into_iter()
        .flatten()
        .collect();

    let mut out = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            fail(format!("line {line}: {}", short_message(&e.to_string())))
        })?;
        let line = row.position().map_or(0, |p| p.line());
        if row.iter().all(str::is_empty) {
            continue; // a blank line
        }
        let number = |k: usize, name: &str| -> Result<f64, FieldError> {
            let cell = row.get(k).unwrap_or_default();
            cell.parse::<f64>().map_err(|_| {
                fail(format!(
                    "line {line}: column `{}`: expected a number of degrees, got \"{}\"",
                    short(name),
                    short(cell)
                ))
            })
        };
        let coordinates = vec![number(lon, &names[lon])?, number(lat, &names[lat])?];
        let mut properties = JsonObject::new();
        properties.insert(
            "id".into(),
            JsonValue::String(row.get(id).unwrap_or_default().to_string()),
        );
        for &(name, k) in &optional {
            let cell = row.get(k).unwrap_or_default();
            if !cell.is_empty() {
                properties.insert(name.into(), typed_value(name, cell));
            }
        }
        out.push((
            format!("{shown} line {line}"),
            Feature {
                geometry: Some(Geometry::new(GeometryValue::Point {
                    coordinates: coordinates.into(),
                })),
                properties: Some(properties),
                ..Feature::default()
            },
        ));
    }
    Ok(out)
}
