//! Reading the files cofre is given — scenarios, plans, point lists, sweep
//! files — without trusting them.
//!
//! [`read_text`] refuses files above [`MAX_INPUT_BYTES`] before reading
//! them (and stops reading there, for pipes and devices that do not know
//! their size), refuses text that is not UTF-8, and skips a UTF-8
//! byte-order mark. [`parse_json`] names the field path of any problem.

use std::io::Read;
use std::path::Path;

/// The largest input file cofre reads: 1 GiB (a plan of two million UAVs
/// is about 600 MB).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Why an input file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The operating system refused.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The file.
        path: String,
        /// What the system said (not a `source`, so it prints once).
        error: std::io::Error,
    },
    /// The file is larger than [`MAX_INPUT_BYTES`].
    #[error("{path}: larger than the limit of {limit} bytes")]
    TooLarge {
        /// The file.
        path: String,
        /// The limit.
        limit: u64,
    },
    /// The file is not UTF-8 text.
    #[error("{path}: not UTF-8 text (byte {offset})")]
    NotText {
        /// The file.
        path: String,
        /// Where the first invalid byte is.
        offset: usize,
    },
}

/// Reads a whole input file as text (see the module docs).
///
/// # Errors
/// [`InputError`] naming the file.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("s.json");
/// std::fs::write(&p, "\u{feff}{}").unwrap();
/// assert_eq!(cofre::plan::input::read_text(&p).unwrap(), "{}");
/// ```
pub fn read_text(path: &Path) -> Result<String, InputError> {
    into_text(path, read_bytes(path)?)
}

/// The bytes read from `path` as text, as [`read_text`] takes them: UTF-8,
/// a byte-order mark skipped.
///
/// # Errors
/// [`InputError::NotText`] naming the file and the first invalid byte.
///
/// # Examples
/// ```
/// use std::path::Path;
/// use cofre::plan::input::into_text;
/// assert_eq!(into_text(Path::new("f"), b"\xef\xbb\xbfid".to_vec()).unwrap(), "id");
/// assert!(into_text(Path::new("f"), vec![b'a', 0xff]).is_err());
/// ```
pub fn into_text(path: &Path, bytes: Vec<u8>) -> Result<String, InputError> {
    let mut text = String::from_utf8(bytes).map_err(|e| InputError::NotText {
        path: path.display().to_string(),
        offset: e.utf8_error().valid_up_to(),
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// Reads a whole input file as bytes (a Shapefile's parts), refusing
/// folders and files above [`MAX_INPUT_BYTES`] as [`read_text`] does.
///
/// # Errors
/// [`InputError`] naming the file.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("f.dbf");
/// std::fs::write(&p, [0u8, 159, 146]).unwrap();
/// assert_eq!(cofre::plan::input::read_bytes(&p).unwrap(), vec![0, 159, 146]);
/// assert!(cofre::plan::input::read_bytes(dir.path()).is_err());
/// ```
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, InputError> {
    read_bytes_at_most(path, MAX_INPUT_BYTES)
}

/// [`read_bytes`] with a limit of its own, `limit` bytes (for parts that are
/// small by nature, such as a Shapefile's `.prj`).
///
/// # Errors
/// [`InputError`] naming the file ([`InputError::TooLarge`] with `limit`).
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("f.prj");
/// std::fs::write(&p, "GEOGCS").unwrap();
/// assert!(cofre::plan::input::read_bytes_at_most(&p, 6).is_ok());
/// assert!(cofre::plan::input::read_bytes_at_most(&p, 5).is_err());
/// ```
pub fn read_bytes_at_most(path: &Path, limit: u64) -> Result<Vec<u8>, InputError> {
    let shown = || path.display().to_string();
    let io = |error| InputError::Io {
        path: shown(),
        error,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    if let Ok(meta) = file.metadata() {
        if meta.is_dir() {
            return Err(io(std::io::Error::other("is a folder")));
        }
        if meta.is_file() && meta.len() > limit {
            return Err(InputError::TooLarge {
                path: shown(),
                limit,
            });
        }
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(InputError::TooLarge {
            path: shown(),
            limit,
        });
    }
    Ok(bytes)
}

pub use crate::geometry::Num;

/// JSON that does not read as what was asked for.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{message}", field.as_ref().map(|f| format!("field `{f}`: ")).unwrap_or_default())]
pub struct JsonError {
    /// The field path the problem lies in (`region.width`, `[1][1]`),
    /// when it lies inside one.
    pub field: Option<String>,
    /// serde's description, with the line and column.
    pub message: String,
}

/// Parses JSON into `T`, naming the field path in the error (`field
/// `region.width`: …`) whenever the problem lies inside one.
///
/// # Errors
/// [`JsonError`]: serde's message with the line and column, and the field
/// path.
///
/// # Examples
/// ```
/// use cofre::plan::input::parse_json;
/// let e = parse_json::<Vec<[f64; 2]>>("[[1, 2], [3, \"x\"]]").unwrap_err();
/// assert_eq!(e.field.as_deref(), Some("[1][1]"));
/// assert!(e.to_string().starts_with("field `[1][1]`"), "{e}");
/// ```
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        JsonError {
            field: (!(path == "." || path == "?" || path.is_empty())).then_some(path),
            message: e.inner().to_string(),
        }
    })?;
    de.end().map_err(|e| JsonError {
        field: None,
        message: e.to_string(),
    })?;
    Ok(value)
}

/// True for Unicode's format characters (general category Cf, Unicode
/// 15.1: zero-width spaces and joiners, bidirectional marks, overrides and
/// isolates, the byte-order mark, tags …) and the line and paragraph
/// separators (Zl, Zp): invisible when printed, so `u2` and `u\u{200b}2`
/// would look alike.
///
/// # Examples
/// ```
/// use cofre::plan::input::is_invisible;
/// assert!(is_invisible('\u{200b}') && is_invisible('\u{202e}') && is_invisible('\u{feff}'));
/// assert!(!is_invisible('u') && !is_invisible('ü') && !is_invisible(' '));
/// ```
pub fn is_invisible(c: char) -> bool {
    matches!(c as u32,
        0x00AD | 0x0600..=0x0605 | 0x061C | 0x06DD | 0x070F | 0x0890..=0x0891 | 0x08E2
        | 0x180E | 0x200B..=0x200F | 0x2028..=0x202E | 0x2060..=0x2064 | 0x2066..=0x206F
        | 0xFEFF | 0xFFF9..=0xFFFB | 0x110BD | 0x110CD | 0x13430..=0x1343F
        | 0x1BCA0..=0x1BCA3 | 0x1D173..=0x1D17A | 0xE0001 | 0xE0020..=0xE007F)
}

/// Refuses a JSON text in which an object gives a key twice (RFC 8259
/// leaves such objects' meaning open; serde's maps keep the last value
/// without a word). One pass over the text, without building it: `O(n)`
/// time, memory for one object's keys at a time along the current path.
///
/// # Errors
/// [`JsonError`] naming the object's path (`features[3].properties`) and
/// the key, with serde's line and column; or the syntax error.
///
/// # Examples
/// ```
/// use cofre::plan::input::no_duplicate_keys;
/// assert!(no_duplicate_keys(r#"{"a": [{"b": 1, "c": 2}], "d": {"b": 1}}"#).is_ok());
/// let e = no_duplicate_keys(r#"{"a": [{"b": 1}, {"b": 1, "b": 2}]}"#).unwrap_err();
/// assert_eq!(e.field.as_deref(), Some("a[1]"));
/// assert!(e.message.starts_with("key `b` is given twice"), "{}", e.message);
/// ```
pub fn no_duplicate_keys(text: &str) -> Result<(), JsonError> {
    use serde::de::{DeserializeSeed, Error, MapAccess, SeqAccess, Visitor};
    use std::cell::RefCell;

    /// Where a value lies: a chain of keys and indices back to the root.
    enum Step<'a> {
        Root,
        Key(&'a Step<'a>, &'a str),
        Index(&'a Step<'a>, usize),
    }
    impl Step<'_> {
        fn text(&self) -> String {
            match self {
                Step::Root => String::new(),
                Step::Key(up, key) => match up.text() {
                    up if up.is_empty() => (*key).to_string(),
                    up => format!("{up}.{key}"),
                },
                Step::Index(up, i) => format!("{}[{i}]", up.text()),
            }
        }
    }
    struct Walk<'a, 'b> {
        at: &'a Step<'a>,
        found: &'b RefCell<Option<String>>,
    }
    impl<'de> DeserializeSeed<'de> for Walk<'_, '_> {
        type Value = ();
        fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
            d.deserialize_any(self)
        }
    }
    impl<'de> Visitor<'de> for Walk<'_, '_> {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("any JSON value")
        }
        fn visit_bool<E>(self, _: bool) -> Result<(), E> {
            Ok(())
        }
        fn visit_i64<E>(self, _: i64) -> Result<(), E> {
            Ok(())
        }
        fn visit_u64<E>(self, _: u64) -> Result<(), E> {
            Ok(())
        }
        fn visit_f64<E>(self, _: f64) -> Result<(), E> {
            Ok(())
        }
        fn visit_str<E>(self, _: &str) -> Result<(), E> {
            Ok(())
        }
        fn visit_unit<E>(self) -> Result<(), E> {
            Ok(())
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
            let mut i = 0;
            loop {
                let at = Step::Index(self.at, i);
                let walk = Walk {
                    at: &at,
                    found: self.found,
                };
                if seq.next_element_seed(walk)?.is_none() {
                    return Ok(());
                }
                i += 1;
            }
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
            let mut seen = std::collections::HashSet::new();
            while let Some(key) = map.next_key::<String>()? {
                if seen.contains(&key) {
                    *self.found.borrow_mut() = Some(self.at.text());
                    // A hostile key may be long: its first 60 characters.
                    let shown: String = key.chars().take(60).collect();
                    let more = if shown.len() < key.len() { "…" } else { "" };
                    return Err(A::Error::custom(format_args!(
                        "key `{shown}{more}` is given twice"
                    )));
                }
                let at = Step::Key(self.at, &key);
                map.next_value_seed(Walk {
                    at: &at,
                    found: self.found,
                })?;
                seen.insert(key);
            }
            Ok(())
        }
    }

    let found = RefCell::new(None);
    let mut de = serde_json::Deserializer::from_str(text);
    let walk = Walk {
        at: &Step::Root,
        found: &found,
    };
    walk.deserialize(&mut de)
        .and_then(|()| de.end())
        .map_err(|e| JsonError {
            field: found.take().filter(|p| !p.is_empty()),
            message: e.to_string(),
        })
}

/// [`parse_json`], also listing the paths of the fields `T` does not know
/// and ignores (`moves[3].speed`), for readers that report them.
///
/// # Errors
/// As [`parse_json`].
///
/// # Examples
/// ```
/// #[derive(serde::Deserialize)]
/// struct P { x: f64 }
/// let (p, unknown) = cofre::plan::input::parse_json_listing::<P>(r#"{"x": 1, "y": 2}"#).unwrap();
/// assert_eq!((p.x, unknown), (1.0, vec!["y".to_string()]));
/// ```
pub fn parse_json_listing<T: serde::de::DeserializeOwned>(
    text: &str,
) -> Result<(T, Vec<String>), JsonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let mut unknown = Vec::new();
    let value: T = {
        let mut note = |path: serde_ignored::Path<'_>| unknown.push(path_text(&path));
        let listing = serde_ignored::Deserializer::new(&mut de, &mut note);
        serde_path_to_error::deserialize(listing).map_err(|e| {
            let path = e.path().to_string();
            JsonError {
                field: (!(path == "." || path == "?" || path.is_empty())).then_some(path),
                message: e.inner().to_string(),
            }
        })?
    };
    de.end().map_err(|e| JsonError {
        field: None,
        message: e.to_string(),
    })?;
    Ok((value, unknown))
}

/// A path as a reader writes it: `moves[3].speed`.
fn path_text(path: &serde_ignored::Path<'_>) -> String {
    use serde_ignored::Path;
    match path {
        Path::Root => String::new(),
        Path::Seq { parent, index } => format!("{}[{index}]", path_text(parent)),
        Path::Map { parent, key } => match path_text(parent) {
            p if p.is_empty() => key.clone(),
            p => format!("{p}.{key}"),
        },
        Path::Some { parent }
        | Path::NewtypeStruct { parent }
        | Path::NewtypeVariant { parent } => path_text(parent),
    }
}

/// Serde helper: deserializes a struct only from a JSON object, refusing
/// the array form that derived `Deserialize` also accepts (`"region":
/// [1000, 1000]` would otherwise read as a width and a height).
///
/// Use as `#[serde(deserialize_with = "crate::plan::input::object")]`.
pub fn object<'de, D, T>(deserializer: D) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    struct Object<T>(std::marker::PhantomData<T>);
    impl<'de, T: serde::Deserialize<'de>> serde::de::Visitor<'de> for Object<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
            T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
        }
    }
    deserializer.deserialize_map(Object(std::marker::PhantomData))
}

/// [`object`] for an optional field (`null` or absent: `None`).
pub fn optional_object<'de, D, T>(deserializer: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound = "T: serde::Deserialize<'de>")]
    struct One<T>(#[serde(deserialize_with = "object")] T);
    let value: Option<One<T>> = serde::Deserialize::deserialize(deserializer)?;
    Ok(value.map(|o| o.0))
}

/// [`objects`] for an optional field.
pub fn optional_objects<'de, D, T>(deserializer: D) -> Result<Option<Vec<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound = "T: serde::Deserialize<'de>")]
    struct Many<T>(#[serde(deserialize_with = "objects")] Vec<T>);
    let value: Option<Many<T>> = serde::Deserialize::deserialize(deserializer)?;
    Ok(value.map(|m| m.0))
}

/// [`object`] for every element of a list.
pub fn objects<'de, D, T>(deserializer: D) -> Result<Vec<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound = "T: serde::Deserialize<'de>")]
    struct One<T>(#[serde(deserialize_with = "object")] T);
    let list: Vec<One<T>> = serde::Deserialize::deserialize(deserializer)?;
    Ok(list.into_iter().map(|o| o.0).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oversized_and_binary_files_are_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bin.json");
        std::fs::write(&p, [b'{', 0xff, b'}']).unwrap();
        let e = read_text(&p).unwrap_err().to_string();
        assert!(e.contains("bin.json") && e.contains("not UTF-8"), "{e}");
        let e = read_text(&dir.path().join("none.json"))
            .unwrap_err()
            .to_string();
        // The OS error once, not twice.
        assert_eq!(e.matches("No such file").count(), 1, "{e}");
        let e = read_text(dir.path()).unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
    }
}
