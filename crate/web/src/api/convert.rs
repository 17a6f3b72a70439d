//! Reading JavaScript values into the core's types, and writing results back as plain JS objects.

use js_sys::{Array, Float64Array, Object, Reflect};
use puma_core::error::InputError;
use serde::Serialize;
use wasm_bindgen::{JsCast, JsError, JsValue};

/// Describes a JS value's kind for an error message ("a string", "undefined", "an object", ...).
pub fn describe(value: &JsValue) -> String {
    if value.is_undefined() {
        "undefined".into()
    } else if value.is_null() {
        "null".into()
    } else if let Some(s) = value.as_string() {
        let shown: String = s.chars().take(20).collect();
        format!("a string ('{shown}')")
    } else if let Some(b) = value.as_bool() {
        format!("a boolean ({b})")
    } else if value.as_f64().is_some() {
        "a number".into()
    } else if Array::is_array(value) {
        "an array".into()
    } else if value.is_function() {
        "a function".into()
    } else {
        "an object".into()
    }
}

/// Reads one finite number.
pub fn read_number(arg: &'static str, index: Option<usize>, value: &JsValue) -> Result<f64, InputError> {
    match value.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(InputError::NotFinite { arg, index, value: x }),
        None => Err(InputError::NotANumber { arg, index, found: describe(value) }),
    }
}

/// Reads an array (or Float64Array) of exactly `N` finite numbers.
pub fn read_array<const N: usize>(arg: &'static str, value: &JsValue) -> Result<[f64; N], InputError> {
    let mut out = [0.0; N];
    if let Some(typed) = value.dyn_ref::<Float64Array>() {
        let got = typed.length() as usize;
        if got != N {
            return Err(InputError::WrongLength { arg, got, expected: N });
        }
        typed.copy_to(&mut out);
        for (i, &x) in out.iter().enumerate() {
            if !x.is_finite() {
                return Err(InputError::NotFinite { arg, index: Some(i), value: x });
            }
        }
        return Ok(out);
    }
    if !Array::is_array(value) {
        return Err(InputError::NotAnArray { arg, found: describe(value) });
    }
    let array: &Array = value.unchecked_ref();
    let got = array.length() as usize;
    if got != N {
        return Err(InputError::WrongLength { arg, got, expected: N });
    }
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = read_number(arg, Some(i), &array.get(i as u32))?;
    }
    Ok(out)
}

/// Turns an input error into the JS `Error` that `function` throws.
pub fn js_error(function: &str, error: &InputError) -> JsError {
    JsError::new(&format!("{function}: {error}"))
}

/// A plain JS array of numbers.
pub fn numbers<'a>(values: impl IntoIterator<Item = &'a f64>) -> Array {
    values.into_iter().map(|&x| JsValue::from_f64(x)).collect()
}

/// A row-major JS array of a matrix's entries (nalgebra stores columns; JS wants rows).
pub fn row_major<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Array {
    let out = Array::new();
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            out.push(&JsValue::from_f64(m[(r, c)]));
        }
    }
    out
}

/// Sets `object[key] = value` on a fresh object (cannot fail for plain objects).
pub fn set(object: &Object, key: &str, value: &JsValue) {
    Reflect::set(object, &JsValue::from_str(key), value).expect("setting a property of a plain object");
}

/// Whether `value` is an object that is neither an array nor a function.
pub fn is_plain_object(value: &JsValue) -> bool {
    value.is_object() && !Array::is_array(value) && !value.is_function()
}

/// The own enumerable property names of a plain object.
pub fn keys(object: &JsValue) -> Vec<String> {
    let object: &Object = object.unchecked_ref();
    Object::keys(object).iter().filter_map(|k| k.as_string()).collect()
}

/// `object[key]` (undefined when it has none).
pub fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// `value` as plain JS data: structs become objects, sequences arrays, `None` null.
pub fn to_js<T: Serialize + ?Sized>(value: &T) -> JsValue {
    value
        .serialize(&serde_wasm_bindgen::Serializer::new().serialize_missing_as_null(true))
        .expect("plain data serializes to JS")
}
