//! Pins the one settings table: every `settings::FIELDS` entry is a field of `Settings` as serde names it
//! for JavaScript (and no other field is), each reads and writes the same value there, and each round-trips
//! through a shareable link; every six-vector takes one number for all six, in the table and in a link.

mod common;

use common::dual_test;
use puma_core::Lab;
use puma_core::settings::{Access, FIELDS, Field, Settings};
use puma_core::share::{decode, encode};
use serde_json::Value;

/// The dotted names of `value`'s leaves (`singularityBound.head`), as the table names nested fields.
fn leaf_names(prefix: &str, value: &Value, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (key, inner) in map {
                let name = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
                leaf_names(&name, inner, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

/// A value inside `field`'s range, different for each `k` (and from the defaults), with at most three
/// decimals so that a link's six digits keep it exactly.
fn inside(field: &Field, k: usize) -> f64 {
    let (lo, hi) = field.range;
    let x = lo + (hi - lo) * (0.05 + 0.9 * (k % 97) as f64 / 97.0);
    ((x * 1000.0).round() / 1000.0).clamp(lo, hi)
}

/// The defaults with `field` changed: a switch flipped, a number moved, a six-vector given six different
/// entries.
fn changed(field: &Field, k: usize) -> Settings {
    let mut s = Settings::default();
    match field.access {
        Access::Flag(get, set) => *set(&mut s) = !get(&Settings::default()),
        Access::Number(..) => {
            field.set_number(&mut s, None, inside(field, k));
        }
        Access::Six(..) => {
            for i in 0..6 {
                field.set_number(&mut s, Some(i), inside(field, 7 * k + i + 1));
            }
        }
    }
    s.validate().unwrap_or_else(|e| panic!("{field:?}: the test's value is invalid: {e}"));
    assert_ne!(s, Settings::default(), "{field:?}: the test's value is the default");
    s
}

/// `field`'s value in `json`, the serialized settings.
fn json_value<'a>(json: &'a Value, field: &Field) -> &'a Value {
    let pointer = format!("/{}", field.name.replace('.', "/"));
    json.pointer(&pointer).unwrap_or_else(|| panic!("{field:?} is not in the serialized settings {json}"))
}

#[dual_test]
fn the_table_names_every_serialized_field_and_no_other() {
    let json = serde_json::to_value(Settings::default()).unwrap();
    let mut serialized = Vec::new();
    leaf_names("", &json, &mut serialized);
    serialized.sort();
    let mut table: Vec<String> = FIELDS.iter().map(|f| f.name.to_string()).collect();
    table.sort();
    assert_eq!(table, serialized, "settings::FIELDS against serde's names of Settings");
}

#[dual_test]
fn every_field_reads_and_writes_the_serialized_value() {
    for (k, field) in FIELDS.iter().enumerate() {
        let s = changed(field, k);
        let json = serde_json::to_value(s).unwrap();
        let found = json_value(&json, field);
        let expected = match field.access {
            Access::Flag(get, _) => Value::from(get(&s)),
            Access::Number(get, _) => Value::from(get(&s)),
            Access::Six(get, _) => Value::from(get(&s).iter().copied().collect::<Vec<f64>>()),
        };
        assert_eq!(found, &expected, "{field:?}: serialized {found}, the table reads {expected}");
        let back: Settings = serde_json::from_value(json).unwrap();
        assert_eq!(back, s, "{field:?}: the serialized settings read back differently");
    }
}

#[dual_test]
fn every_field_round_trips_through_a_link() {
    for (k, field) in FIELDS.iter().enumerate() {
        let s = changed(field, k);
        let lab = Lab::new(s).unwrap();
        let link = encode(&lab);
        assert!(link.contains(&format!("&{}=", field.name)), "{field:?}: the link {link} does not name it");
        let (shared, problems) = decode(&link);
        assert!(problems.is_empty(), "{field:?}: the link {link} has problems {problems:?}");
        assert_eq!(shared.settings, s, "{field:?}: the link {link} restores other settings");
    }
}

#[dual_test]
fn every_field_changed_at_once_round_trips_through_a_link() {
    let mut s = Settings::default();
    for (k, field) in FIELDS.iter().enumerate() {
        let one = changed(field, k);
        match field.access {
            Access::Flag(get, set) => *set(&mut s) = get(&one),
            Access::Number(get, set) => *set(&mut s) = get(&one),
            Access::Six(get, set) => *set(&mut s) = *get(&one),
        }
    }
    // The servo rate, the gains and the bounds together must still be a valid whole.
    s.validate().unwrap();
    let link = encode(&Lab::new(s).unwrap());
    let (shared, problems) = decode(&link);
    assert!(problems.is_empty(), "the link {link} has problems {problems:?}");
    assert_eq!(shared.settings, s, "the link {link} restores other settings");
}

#[dual_test]
fn every_six_vector_takes_one_number_for_all_six() {
    for (k, field) in FIELDS.iter().enumerate() {
        let Access::Six(get, _) = field.access else { continue };
        let x = inside(field, k);
        let mut s = Settings::default();
        assert!(field.set_number(&mut s, None, x), "{field:?}");
        assert!(get(&s).iter().all(|&v| v == x), "{field:?}: set to {x} gives {:?}", get(&s));
        let (shared, problems) = decode(&format!("{}={x}", field.name));
        assert!(problems.is_empty(), "{field:?}: the link {}={x} has problems {problems:?}", field.name);
        assert_eq!(shared.settings, s, "{field:?}: the link {}={x}", field.name);
    }
}
