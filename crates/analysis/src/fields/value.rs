//! The one conversion of a front end's loosely typed field values ([`Value`]: what a TOML file, a
//! JSON request, a Python keyword or a parsed flag holds) to the typed fields of the mission,
//! by the kind of each field in [`super::FIELDS`]. Each front end keeps the wording of its type
//! errors ([`Dialect`]): a mission file's are serde's (`invalid type: string "x", expected f64`),
//! a request's and a keyword's name the field (`nd-speed: expected a number, got a string`).

use super::field::{Field, Kind};
use crate::error::input;
use crate::InputError;
use serde::de::{Error as _, Unexpected};
use std::path::PathBuf;

/// A field's value as a front end holds it, before the field's kind is applied.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A string (a quantity with its unit, a choice, a path, a name).
    Text(String),
    /// A floating-point number.
    Float(f64),
    /// An integer (wide enough for every `i64` and `u64`).
    Int(i128),
    /// A boolean.
    Bool(bool),
    /// A list (refused by every field).
    List,
    /// A table or object (refused by every field).
    Table,
    /// Anything else, by the front end's name of its type (a Python `NoneType`, a TOML datetime).
    Other(String),
}

/// Which front end gave the values: it decides the wording of type errors only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Dialect {
    /// Parsed command-line flags (clap has already checked the types).
    Cli,
    /// A TOML mission file: serde's messages, without the key (the reader names the file).
    Toml,
    /// A JSON request of the server: `key: expected ..., got a string`.
    Json,
    /// Python keyword arguments: `key: expected ..., got str`.
    Python,
}

impl Value {
    /// A TOML value.
    pub fn from_toml(v: &toml::Value) -> Value {
        match v {
            toml::Value::String(s) => Value::Text(s.clone()),
            toml::Value::Integer(i) => Value::Int(i128::from(*i)),
            toml::Value::Float(x) => Value::Float(*x),
            toml::Value::Boolean(b) => Value::Bool(*b),
            // As serde reads it from a TOML file: the datetime's text.
            toml::Value::Datetime(d) => Value::Text(d.to_string()),
            toml::Value::Array(_) => Value::List,
            toml::Value::Table(_) => Value::Table,
        }
    }

    /// A JSON value (`null` is "not given": the caller drops it).
    pub fn from_json(v: &serde_json::Value) -> Value {
        match v {
            serde_json::Value::String(s) => Value::Text(s.clone()),
            serde_json::Value::Number(n) => match (n.as_i64(), n.as_u64()) {
                (Some(i), _) => Value::Int(i128::from(i)),
                (_, Some(u)) => Value::Int(i128::from(u)),
                _ => Value::Float(n.as_f64().unwrap_or(f64::NAN)),
            },
            serde_json::Value::Bool(b) => Value::Bool(*b),
            serde_json::Value::Array(_) => Value::List,
            serde_json::Value::Object(_) => Value::Table,
            serde_json::Value::Null => Value::Other("null".into()),
        }
    }

    /// serde's description of the value (for messages in serde's wording).
    pub fn unexpected(&self) -> Unexpected<'_> {
        match self {
            Value::Text(s) => Unexpected::Str(s),
            Value::Float(x) => Unexpected::Float(*x),
            Value::Int(i) => match i64::try_from(*i) {
                Ok(i) => Unexpected::Signed(i),
                Err(_) => Unexpected::Unsigned(*i as u64),
            },
            Value::Bool(b) => Unexpected::Bool(*b),
            Value::List => Unexpected::Seq,
            Value::Table => Unexpected::Map,
            Value::Other(s) => Unexpected::Other(s),
        }
    }

    /// The type of the value as the dialect names it in its messages.
    fn type_name(&self, d: Dialect) -> String {
        let python = d == Dialect::Python;
        match self {
            Value::Text(_) if python => "str".into(),
            Value::Float(_) if python => "float".into(),
            Value::Int(_) if python => "int".into(),
            Value::Bool(_) if python => "bool".into(),
            Value::List if python => "list".into(),
            Value::Table if python => "dict".into(),
            Value::Text(_) => "a string".into(),
            Value::Float(_) | Value::Int(_) => "a number".into(),
            Value::Bool(_) => "a boolean".into(),
            Value::List => "an array".into(),
            Value::Table => "an object".into(),
            Value::Other(s) => s.clone(),
        }
    }

    /// The number of a JSON value for the count message (`got 2.5`).
    fn shown(&self) -> String {
        match self {
            Value::Float(x) => format!("{x}"),
            Value::Int(i) => format!("{i}"),
            _ => String::new(),
        }
    }
}

/// The type error of `v` for field `f`: serde's `invalid type` with `serde_expected` (TOML), or
/// `field: expected {expected}, got {type}` (the other dialects).
fn type_error(f: &Field, v: &Value, d: Dialect, serde_expected: &str, expected: &str) -> InputError {
    match d {
        Dialect::Toml => {
            input(serde::de::value::Error::invalid_type(v.unexpected(), &serde_expected).to_string())
        }
        _ => input(format!("{}: expected {expected}, got {}", f.name, v.type_name(d))),
    }
}

/// The message serde writes for an unknown key `key` of a struct with the fields `expected`.
pub fn unknown_key(key: &str, expected: &[&str]) -> String {
    let list = match expected {
        [] => return format!("unknown field `{key}`, there are no fields"),
        [a] => format!("`{a}`"),
        [a, b] => format!("`{a}` or `{b}`"),
        all => format!(
            "one of {}",
            all.iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    format!("unknown field `{key}`, expected {list}")
}

/// A field's typed value from a [`Value`], by the field's [`Kind`].
pub trait FromValue: Sized {
    /// Converts `v` for `f` (errors worded for `d`).
    fn from_value(v: &Value, f: &Field, d: Dialect) -> Result<Self, InputError>;
}

impl FromValue for String {
    fn from_value(v: &Value, f: &Field, d: Dialect) -> Result<Self, InputError> {
        match (f.kind, v) {
            (_, Value::Text(s)) => Ok(s.clone()),
            (Kind::Quantity(_), Value::Float(x)) => Ok(format!("{x}")),
            (Kind::Quantity(_), Value::Int(i)) => Ok(format!("{}", *i as f64)),
            (Kind::Quantity(_), _) => {
                const Q: &str = "a number (SI) or a string with a unit such as \"75mN\"";
                Err(type_error(f, v, d, Q, Q))
            }
            _ => Err(type_error(f, v, d, "a string", "a string")),
        }
    }
}

impl FromValue for f64 {
    fn from_value(v: &Value, f: &Field, d: Dialect) -> Result<Self, InputError> {
        match v {
            Value::Float(x) => Ok(*x),
            Value::Int(i) => Ok(*i as f64),
            Value::Text(s) if f.kind == Kind::Angle && d != Dialect::Toml => {
                crate::units::angle_deg(s).map_err(|e| input(format!("{}: {e}", f.name)))
            }
            _ if f.kind == Kind::Angle && d == Dialect::Json => Err(type_error(
                f,
                v,
                d,
                "f64",
                "an angle in degrees (a number or a string such as \"5deg\")",
            )),
            _ => Err(type_error(f, v, d, "f64", "a number")),
        }
    }
}

impl FromValue for u64 {
    fn from_value(v: &Value, f: &Field, d: Dialect) -> Result<Self, InputError> {
        match (v, d) {
            (Value::Int(i), _) if u64::try_from(*i).is_ok() => Ok(*i as u64),
            (Value::Int(_), Dialect::Toml) => Err(input(
                serde::de::value::Error::invalid_value(v.unexpected(), &"u64").to_string(),
            )),
            (Value::Int(_) | Value::Float(_), Dialect::Json) => Err(input(format!(
                "{}: expected a whole number >= 0, got {}",
                f.name,
                v.shown()
            ))),
            (_, Dialect::Json) => Err(type_error(f, v, d, "u64", "a whole number")),
            _ => Err(type_error(f, v, d, "u64", "a whole number >= 0")),
        }
    }
}

impl FromValue for bool {
    fn from_value(v: &Value, f: &Field, d: Dialect) -> Result<Self, InputError> {
        match v {
            Value::Bool(b) => Ok(*b),
            _ if d == Dialect::Python => Err(type_error(f, v, d, "", "True or False")),
            _ => Err(type_error(f, v, d, "a boolean", "true or false")),
        }
    }
}

impl FromValue for PathBuf {
    fn from_value(v: &Value, f: &Field, d: Dialect) -> Result<Self, InputError> {
        match v {
            Value::Text(s) => Ok(PathBuf::from(s)),
            _ => Err(type_error(f, v, d, "path string", "a string")),
        }
    }
}

/// The fields of a flat struct of optional scalars (the CLI's parsed flag groups, with
/// `#[derive(Serialize)]` and kebab-case names) as `(name, value)` pairs; `None` is left out.
pub fn values_of<T: serde::Serialize>(t: &T) -> Result<Vec<(String, Value)>, InputError> {
    let mut out = Vec::new();
    t.serialize(flat::Fields(&mut out))
        .map_err(|e| input(format!("fields: {e}")))?;
    Ok(out)
}

/// A serde serializer of flat structs of optional scalars into [`Value`]s.
mod flat {
    use super::Value;
    use serde::ser::{self, Impossible, Serialize};

    #[derive(Debug)]
    pub struct Error(String);
    impl std::fmt::Display for Error {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(&self.0)
        }
    }
    impl std::error::Error for Error {}
    impl ser::Error for Error {
        fn custom<T: std::fmt::Display>(msg: T) -> Self {
            Error(msg.to_string())
        }
    }
    fn unsupported<T>() -> Result<T, Error> {
        Err(Error(
            "only flat structs of optional scalars are supported".into(),
        ))
    }

    /// The struct's serializer.
    pub struct Fields<'a>(pub &'a mut Vec<(String, Value)>);

    impl ser::SerializeStruct for Fields<'_> {
        type Ok = ();
        type Error = Error;
        fn serialize_field<T: ?Sized + Serialize>(
            &mut self,
            key: &'static str,
            value: &T,
        ) -> Result<(), Error> {
            if let Some(v) = value.serialize(Scalar)? {
                self.0.push((key.to_string(), v));
            }
            Ok(())
        }
        fn end(self) -> Result<(), Error> {
            Ok(())
        }
    }

    macro_rules! refuse {
        ($($f:ident($($t:ty),*)),* $(,)?) => {
            $(fn $f(self, $(_: $t),*) -> Result<Self::Ok, Error> { unsupported() })*
        };
    }

    impl<'a> ser::Serializer for Fields<'a> {
        type Ok = ();
        type Error = Error;
        type SerializeSeq = Impossible<(), Error>;
        type SerializeTuple = Impossible<(), Error>;
        type SerializeTupleStruct = Impossible<(), Error>;
        type SerializeTupleVariant = Impossible<(), Error>;
        type SerializeMap = Impossible<(), Error>;
        type SerializeStruct = Fields<'a>;
        type SerializeStructVariant = Impossible<(), Error>;
        fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Error> {
            Ok(self)
        }
        refuse!(
            serialize_bool(bool),
            serialize_i8(i8),
            serialize_i16(i16),
            serialize_i32(i32),
            serialize_i64(i64),
            serialize_u8(u8),
            serialize_u16(u16),
            serialize_u32(u32),
            serialize_u64(u64),
            serialize_f32(f32),
            serialize_f64(f64),
            serialize_char(char),
            serialize_str(&str),
            serialize_bytes(&[u8]),
            serialize_none(),
            serialize_unit(),
            serialize_unit_struct(&'static str),
            serialize_unit_variant(&'static str, u32, &'static str),
        );
        fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<(), Error> {
            unsupported()
        }
        fn serialize_newtype_struct<T: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: &T,
        ) -> Result<(), Error> {
            unsupported()
        }
        fn serialize_newtype_variant<T: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<(), Error> {
            unsupported()
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Error> {
            unsupported()
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Error> {
            unsupported()
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, Error> {
            unsupported()
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, Error> {
            unsupported()
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Error> {
            unsupported()
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, Error> {
            unsupported()
        }
    }

    /// One field's value: `None` for a field not given.
    struct Scalar;

    macro_rules! scalar {
        ($($f:ident($t:ty) => $v:expr),* $(,)?) => {
            $(fn $f(self, x: $t) -> Result<Option<Value>, Error> { Ok(Some($v(x))) })*
        };
    }

    impl ser::Serializer for Scalar {
        type Ok = Option<Value>;
        type Error = Error;
        type SerializeSeq = Impossible<Option<Value>, Error>;
        type SerializeTuple = Impossible<Option<Value>, Error>;
        type SerializeTupleStruct = Impossible<Option<Value>, Error>;
        type SerializeTupleVariant = Impossible<Option<Value>, Error>;
        type SerializeMap = Impossible<Option<Value>, Error>;
        type SerializeStruct = Impossible<Option<Value>, Error>;
        type SerializeStructVariant = Impossible<Option<Value>, Error>;
        scalar!(
            serialize_bool(bool) => Value::Bool,
            serialize_i8(i8) => |x| Value::Int(i128::from(x)),
            serialize_i16(i16) => |x| Value::Int(i128::from(x)),
            serialize_i32(i32) => |x| Value::Int(i128::from(x)),
            serialize_i64(i64) => |x| Value::Int(i128::from(x)),
            serialize_u8(u8) => |x| Value::Int(i128::from(x)),
            serialize_u16(u16) => |x| Value::Int(i128::from(x)),
            serialize_u32(u32) => |x| Value::Int(i128::from(x)),
            serialize_u64(u64) => |x| Value::Int(i128::from(x)),
            serialize_f32(f32) => |x| Value::Float(f64::from(x)),
            serialize_f64(f64) => Value::Float,
            serialize_str(&str) => |x: &str| Value::Text(x.to_string()),
        );
        fn serialize_none(self) -> Result<Option<Value>, Error> {
            Ok(None)
        }
        fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<Option<Value>, Error> {
            v.serialize(self)
        }
        fn serialize_char(self, c: char) -> Result<Option<Value>, Error> {
            Ok(Some(Value::Text(c.to_string())))
        }
        fn serialize_bytes(self, _: &[u8]) -> Result<Option<Value>, Error> {
            unsupported()
        }
        fn serialize_unit(self) -> Result<Option<Value>, Error> {
            Ok(None)
        }
        fn serialize_unit_struct(self, _: &'static str) -> Result<Option<Value>, Error> {
            Ok(None)
        }
        fn serialize_unit_variant(
            self,
            _: &'static str,
            _: u32,
            v: &'static str,
        ) -> Result<Option<Value>, Error> {
            Ok(Some(Value::Text(v.to_string())))
        }
        fn serialize_newtype_struct<T: ?Sized + Serialize>(
            self,
            _: &'static str,
            v: &T,
        ) -> Result<Option<Value>, Error> {
            v.serialize(self)
        }
        fn serialize_newtype_variant<T: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<Option<Value>, Error> {
            unsupported()
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Error> {
            unsupported()
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Error> {
            unsupported()
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, Error> {
            unsupported()
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, Error> {
            unsupported()
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Error> {
            unsupported()
        }
        fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, Error> {
            unsupported()
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, Error> {
            unsupported()
        }
    }
}
