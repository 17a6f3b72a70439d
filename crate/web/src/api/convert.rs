//! Reading JavaScript values into the core's types, and writing results back as plain JS objects.
//!
//! An argument may be anything a script can build: a getter that throws, a Proxy whose traps throw, a
//! revoked Proxy, a string of millions of characters. Every read here that can run script code goes
//! through an import that returns `Result` (`Reflect`, `Function::call`, or one declared `catch` below),
//! so that what it throws becomes the call's own `InputError::Unreadable` instead of unwinding through
//! wasm (which would leave the `Lab` borrowed for good and leak wasm stack). Strings are measured before
//! they are copied into wasm memory, so a huge one is never copied.

use js_sys::{Array, Float64Array, Function, JsString, Object, Reflect, Symbol};
use puma_core::error::InputError;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// `Array.isArray(value)`, which throws for a revoked Proxy.
    #[wasm_bindgen(js_namespace = Array, js_name = isArray, catch)]
    fn try_is_array(value: &JsValue) -> Result<bool, JsValue>;

    /// `Object.keys(object)`, which runs a Proxy's `ownKeys` and `getOwnPropertyDescriptor` traps.
    #[wasm_bindgen(js_namespace = Object, js_name = keys, catch)]
    fn try_keys(object: &JsValue) -> Result<Array, JsValue>;
}

/// The longest string copied whole into wasm \[UTF-16 code units\]; longer ones are cut first.
const STRING_MAX: u32 = 100;

/// `value` as a Rust string if it is a JS string, cut to `STRING_MAX` code units (and "…") before it is
/// copied out of JavaScript.
pub fn short_string(value: &JsValue) -> Option<String> {
    let text: &JsString = value.dyn_ref()?;
    if text.length() <= STRING_MAX {
        return text.as_string();
    }
    text.slice(0, STRING_MAX).as_string().map(|s| s + "…")
}

/// `a` or `an` before a type name ("a Date", "an Int8Array").
fn article(name: &str) -> String {
    let vowel = name.starts_with(['a', 'e', 'i', 'o', 'u', 'A', 'E', 'I', 'O', 'U']);
    format!("{} {name}", if vowel { "an" } else { "a" })
}

/// `%TypedArray%.prototype`'s own getters, which read a typed array's internal slots without looking at
/// its prototype chain or its own properties (either may be a Proxy or lie).
struct TypedArrayGetters {
    /// The `Symbol.toStringTag` getter: the array's type name, or undefined for anything else.
    name: Function,
    /// The `length` getter: its length (0 once its buffer is detached).
    length: Function,
}

thread_local! {
    static TYPED_ARRAY: TypedArrayGetters = {
        let float64_prototype = Object::get_prototype_of(&Float64Array::new_with_length(0));
        let prototype = Object::get_prototype_of(&float64_prototype);
        let getter = |key: &JsValue| -> Function {
            let descriptor = Reflect::get_own_property_descriptor(&prototype, key)
                .unwrap_or_else(|_| panic!("%TypedArray%.prototype is an ordinary object"));
            Reflect::get(&descriptor, &"get".into())
                .unwrap_or_else(|_| panic!("a property descriptor is a plain object"))
                .unchecked_into()
        };
        TypedArrayGetters { name: getter(&Symbol::to_string_tag().into()), length: getter(&"length".into()) }
    };
}

/// The type of a typed array ("Float64Array"), or `None` for anything else (a Proxy of one included).
fn typed_array_name(value: &JsValue) -> Option<String> {
    if !value.is_object() {
        return None;
    }
    TYPED_ARRAY.with(|g| g.name.call0(value).ok().as_ref().and_then(short_string))
}

/// `Array.isArray(value)`; reading a revoked Proxy is an error naming `arg`.
pub fn is_array(arg: &'static str, value: &JsValue) -> Result<bool, InputError> {
    try_is_array(value).map_err(|thrown| unreadable(arg, None, &thrown))
}

/// Describes a JS value's kind for an error message ("a string ('abc')", "undefined", "an object",
/// "a Date", "a Float32Array", ...). Never throws: what cannot be read is "an object".
pub fn describe(value: &JsValue) -> String {
    if value.is_undefined() {
        "undefined".into()
    } else if value.is_null() {
        "null".into()
    } else if value.is_string() {
        let text = short_string(value).unwrap_or_default();
        let shown: String = text.chars().take(20).collect();
        let cut = if shown.len() < text.len() { "…" } else { "" };
        format!("a string ('{shown}{cut}')")
    } else if let Some(b) = value.as_bool() {
        format!("a boolean ({b})")
    } else if value.as_f64().is_some() {
        "a number".into()
    } else if value.is_symbol() {
        "a symbol".into()
    } else if value.is_bigint() {
        "a bigint".into()
    } else if value.is_function() {
        "a function".into()
    } else if let Some(name) = typed_array_name(value) {
        article(&name)
    } else if try_is_array(value).unwrap_or(false) {
        "an array".into()
    } else {
        class_name(value).map_or_else(|| "an object".into(), |name| article(&name))
    }
}

/// The name of an object's class when it is not a plain object ("Date", "Map", "RegExp"), read through
/// `Reflect`; `None` for plain objects and whatever cannot be read.
fn class_name(value: &JsValue) -> Option<String> {
    let prototype = Reflect::get_prototype_of(value).ok()?;
    if prototype.is_null() || prototype == object_prototype() {
        return None;
    }
    let constructor = Reflect::get(&prototype, &"constructor".into()).ok()?;
    let name = short_string(&Reflect::get(&constructor, &"name".into()).ok()?)?;
    let plain = name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '$');
    (plain && !name.is_empty()).then_some(name)
}

/// `Object.prototype`.
fn object_prototype() -> Object {
    Object::get_prototype_of(&Object::new())
}

/// What a read threw, for a message: "Error: x" for an error, the value described otherwise.
fn thrown_text(thrown: &JsValue) -> String {
    if thrown.is_string() {
        return format!("'{}'", short_string(thrown).unwrap_or_default());
    }
    if thrown.is_object() {
        let text = |key: &str| Reflect::get(thrown, &key.into()).ok().as_ref().and_then(short_string);
        if let Some(message) = text("message") {
            return format!("{}: {message}", text("name").unwrap_or_else(|| "Error".into()));
        }
    }
    describe(thrown)
}

/// The error for a read of `arg` (element `index`) that threw `thrown`.
pub fn unreadable(arg: &'static str, index: Option<usize>, thrown: &JsValue) -> InputError {
    InputError::Unreadable { arg, index, thrown: thrown_text(thrown) }
}

/// Reads one finite number.
pub fn read_number(arg: &'static str, index: Option<usize>, value: &JsValue) -> Result<f64, InputError> {
    match value.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(InputError::NotFinite { arg, index, value: x }),
        None => Err(InputError::NotANumber { arg, index, found: describe(value) }),
    }
}

/// Reads an array (or Float64Array) of exactly `N` finite numbers; other typed arrays are refused by name.
pub fn read_array<const N: usize>(arg: &'static str, value: &JsValue) -> Result<[f64; N], InputError> {
    let length = match typed_array_name(value).as_deref() {
        Some("Float64Array") => TYPED_ARRAY.with(|g| g.length.call0(value)),
        Some(name) => return Err(InputError::NotAnArray { arg, found: article(name) }),
        None if is_array(arg, value)? => Reflect::get(value, &"length".into()),
        None => return Err(InputError::NotAnArray { arg, found: describe(value) }),
    };
    let length = length.map_err(|thrown| unreadable(arg, None, &thrown))?;
    match length.as_f64() {
        Some(got) if got == N as f64 => {}
        Some(got) if got >= 0.0 && got.fract() == 0.0 => {
            return Err(InputError::WrongLength { arg, got: got as usize, expected: N });
        }
        _ => {
            return Err(InputError::Invalid {
                arg,
                reason: format!("has a length that is {}, not a whole number", describe(&length)),
            });
        }
    }
    let mut out = [0.0; N];
    for (i, slot) in out.iter_mut().enumerate() {
        let element =
            Reflect::get_u32(value, i as u32).map_err(|thrown| unreadable(arg, Some(i), &thrown))?;
        *slot = read_number(arg, Some(i), &element)?;
    }
    Ok(out)
}

/// Turns an input error into the JS `Error` that `function` throws. The core keeps each part of a message
/// short; the cut at `MESSAGE_MAX` characters only guarantees the bound.
pub fn js_error(function: &str, error: &InputError) -> JsError {
    /// The longest message thrown \[characters\].
    const MESSAGE_MAX: usize = 299;
    let message = format!("{function}: {error}");
    match message.char_indices().nth(MESSAGE_MAX - 1) {
        Some((end, _)) => JsError::new(&format!("{}…", &message[..end])),
        None => JsError::new(&message),
    }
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
    Reflect::set(object, &JsValue::from_str(key), value)
        .unwrap_or_else(|_| panic!("setting a property of a plain object"));
}

/// Whether `value` is a plain object: `{ ... }` or `Object.create(null)`, or a Proxy of one; not an
/// array, a function, a Date, a Map, a RegExp or an instance of any other class. Reading the prototype of
/// a Proxy that throws is an error naming `arg`.
pub fn is_plain_object(arg: &'static str, value: &JsValue) -> Result<bool, InputError> {
    if !value.is_object() {
        return Ok(false);
    }
    let prototype = Reflect::get_prototype_of(value).map_err(|thrown| unreadable(arg, None, &thrown))?;
    Ok(prototype.is_null() || prototype == object_prototype())
}

/// The own enumerable property names of a plain object: a JS array of strings, read one by one by the
/// caller (an object of millions of keys is not copied into wasm).
pub fn keys(arg: &'static str, object: &JsValue) -> Result<Array, InputError> {
    try_keys(object).map_err(|thrown| unreadable(arg, None, &thrown))
}

/// `object[key]` (undefined when it has none); a getter or trap that throws is an error naming `arg`.
pub fn get(arg: &'static str, object: &JsValue, key: &JsValue) -> Result<JsValue, InputError> {
    Reflect::get(object, key).map_err(|thrown| unreadable(arg, None, &thrown))
}

/// `value` as plain JS data: structs become objects, sequences arrays, `None` null.
pub fn to_js<T: ToJs + ?Sized>(value: &T) -> JsValue {
    value.to_js()
}

/// A value JavaScript reads as plain data: a number, a boolean, a string, null, an array or an object
/// (`spec/js-api.md` gives each shape). Written by hand rather than by serde: serde's derive and
/// serde-wasm-bindgen's serializer took 7.3 KiB of gzip in the API module, this takes 3.5.
pub trait ToJs {
    fn to_js(&self) -> JsValue;
}

/// A plain object with `fields` in this order (the order `Object.keys` then lists them in).
pub fn object(fields: &[(&str, JsValue)]) -> JsValue {
    let object = Object::new();
    for (key, value) in fields {
        set(&object, key, value);
    }
    object.into()
}

impl ToJs for f64 {
    fn to_js(&self) -> JsValue {
        JsValue::from_f64(*self)
    }
}

impl ToJs for bool {
    fn to_js(&self) -> JsValue {
        JsValue::from_bool(*self)
    }
}

/// Counts as numbers (all of them far below 2⁵³, where a double stops being exact).
macro_rules! count_to_js {
    ($($t:ty),*) => {$(
        impl ToJs for $t {
            fn to_js(&self) -> JsValue {
                JsValue::from_f64(*self as f64)
            }
        }
    )*};
}
count_to_js!(u32, u64, usize);

impl ToJs for str {
    fn to_js(&self) -> JsValue {
        JsValue::from_str(self)
    }
}

impl ToJs for String {
    fn to_js(&self) -> JsValue {
        JsValue::from_str(self)
    }
}

impl<T: ToJs + ?Sized> ToJs for &T {
    fn to_js(&self) -> JsValue {
        (**self).to_js()
    }
}

impl<T: ToJs> ToJs for Option<T> {
    fn to_js(&self) -> JsValue {
        self.as_ref().map_or(JsValue::NULL, T::to_js)
    }
}

impl<T: ToJs> ToJs for [T] {
    fn to_js(&self) -> JsValue {
        self.iter().map(T::to_js).collect::<Array>().into()
    }
}

impl<T: ToJs> ToJs for Vec<T> {
    fn to_js(&self) -> JsValue {
        self.as_slice().to_js()
    }
}

impl ToJs for [f64; 4] {
    fn to_js(&self) -> JsValue {
        numbers(self).into()
    }
}

impl ToJs for [f64; 6] {
    fn to_js(&self) -> JsValue {
        numbers(self).into()
    }
}

impl ToJs for nalgebra::Vector3<f64> {
    fn to_js(&self) -> JsValue {
        numbers(self.as_slice()).into()
    }
}

impl ToJs for nalgebra::Vector6<f64> {
    fn to_js(&self) -> JsValue {
        numbers(self.as_slice()).into()
    }
}
