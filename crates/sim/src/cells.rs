//! The fields of a flat serde struct as named cells, in declaration order: how the output files
//! get their columns from a row type without a second list of names: the sweep's result rows
//! (`sandhopper_sweep::Metrics`) and the time series (`crate::output::HistoryCsvRow`).
//!
//! [`fields_of`] runs the struct's derived `Serialize` into a serializer that records each
//! field's name and scalar value exactly (an `f64` stays the same bits, NaN included), which
//! no text format would guarantee.

use serde::Serialize;
use serde::ser::{self, Impossible, SerializeStruct};
use thiserror::Error;

/// One cell of a row.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Number(f64),
    /// No value (`None`): an empty CSV cell, JSON `null`.
    Missing,
    Bool(bool),
    Text(String),
}

/// A value that is not a flat struct of scalars.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct CellError(String);

impl ser::Error for CellError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        CellError(msg.to_string())
    }
}

/// The fields of `value` (a struct of numbers, options, booleans and text), in order.
pub fn fields_of<T: Serialize>(value: &T) -> Result<Vec<(&'static str, Cell)>, CellError> {
    let mut fields = Fields(Vec::new());
    value.serialize(&mut fields)?;
    Ok(fields.0)
}

struct Fields(Vec<(&'static str, Cell)>);

fn not_flat<T>(what: &str) -> Result<T, CellError> {
    Err(CellError(format!(
        "expected a struct of scalars, got {what}"
    )))
}

/// The serializer of one field's value.
struct CellSerializer;

macro_rules! number_cells {
    ($($method:ident: $t:ty),*) => {
        $(fn $method(self, v: $t) -> Result<Cell, CellError> {
            Ok(Cell::Number(v as f64))
        })*
    };
}

/// The compound forms neither serializer takes (a cell is a scalar; a row is one flat
/// struct): sequences, tuples, maps and enums with data, each refused by name.
macro_rules! rejects_compounds {
    ($ok:ty) => {
        fn serialize_newtype_variant<T: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<$ok, CellError> {
            not_flat("an enum with data")
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, CellError> {
            not_flat("a sequence")
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, CellError> {
            not_flat("a tuple")
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, CellError> {
            not_flat("a tuple struct")
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, CellError> {
            not_flat("an enum with data")
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, CellError> {
            not_flat("a map")
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, CellError> {
            not_flat("an enum with data")
        }
    };
}

impl ser::Serializer for CellSerializer {
    type Ok = Cell;
    type Error = CellError;
    type SerializeSeq = Impossible<Cell, CellError>;
    type SerializeTuple = Impossible<Cell, CellError>;
    type SerializeTupleStruct = Impossible<Cell, CellError>;
    type SerializeTupleVariant = Impossible<Cell, CellError>;
    type SerializeMap = Impossible<Cell, CellError>;
    type SerializeStruct = Impossible<Cell, CellError>;
    type SerializeStructVariant = Impossible<Cell, CellError>;

    number_cells!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
        serialize_f32: f32, serialize_f64: f64);

    fn serialize_bool(self, v: bool) -> Result<Cell, CellError> {
        Ok(Cell::Bool(v))
    }
    fn serialize_char(self, v: char) -> Result<Cell, CellError> {
        Ok(Cell::Text(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Cell, CellError> {
        Ok(Cell::Text(v.to_string()))
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<Cell, CellError> {
        not_flat("bytes")
    }
    fn serialize_none(self) -> Result<Cell, CellError> {
        Ok(Cell::Missing)
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<Cell, CellError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Cell, CellError> {
        Ok(Cell::Missing)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Cell, CellError> {
        Ok(Cell::Missing)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Cell, CellError> {
        Ok(Cell::Text(variant.to_string()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Cell, CellError> {
        v.serialize(self)
    }
    rejects_compounds!(Cell);
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, CellError> {
        not_flat("a nested struct")
    }
}

/// The outer serializer: accepts one struct and hands each field to [`CellSerializer`].
impl ser::Serializer for &mut Fields {
    type Ok = ();
    type Error = CellError;
    type SerializeSeq = Impossible<(), CellError>;
    type SerializeTuple = Impossible<(), CellError>;
    type SerializeTupleStruct = Impossible<(), CellError>;
    type SerializeTupleVariant = Impossible<(), CellError>;
    type SerializeMap = Impossible<(), CellError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), CellError>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, CellError> {
        Ok(self)
    }

    fn serialize_bool(self, _: bool) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_i8(self, _: i8) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_i16(self, _: i16) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_i32(self, _: i32) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_i64(self, _: i64) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_u8(self, _: u8) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_u16(self, _: u16) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_u32(self, _: u32) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_u64(self, _: u64) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_f32(self, _: f32) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_f64(self, _: f64) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_char(self, _: char) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_str(self, _: &str) -> Result<(), CellError> {
        not_flat("a scalar")
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), CellError> {
        not_flat("bytes")
    }
    fn serialize_none(self) -> Result<(), CellError> {
        not_flat("an option")
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<(), CellError> {
        not_flat("an option")
    }
    fn serialize_unit(self) -> Result<(), CellError> {
        not_flat("a unit")
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), CellError> {
        not_flat("a unit struct")
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<(), CellError> {
        not_flat("an enum")
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), CellError> {
        v.serialize(self)
    }
    rejects_compounds!(());
}

impl SerializeStruct for &mut Fields {
    type Ok = ();
    type Error = CellError;

    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), CellError> {
        let cell = value.serialize(CellSerializer)?;
        self.0.push((key, cell));
        Ok(())
    }

    fn end(self) -> Result<(), CellError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[derive(Serialize)]
    struct Row {
        a: f64,
        b: Option<f64>,
        c: bool,
        d: String,
        e: u32,
    }

    #[test]
    fn fields_in_order_bits_exact() {
        let x = -1.234_567_890_123_456_7e-300;
        let f = fields_of(&Row {
            a: x,
            b: None,
            c: true,
            d: "t".into(),
            e: 3,
        })
        .unwrap();
        let names: Vec<&str> = f.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["a", "b", "c", "d", "e"]);
        assert!(matches!(f[0].1, Cell::Number(v) if v.to_bits() == x.to_bits()));
        assert_eq!(f[1].1, Cell::Missing);
        assert_eq!(f[4].1, Cell::Number(3.0));
        assert!(fields_of(&vec![1.0]).is_err());
        assert!(fields_of(&1.0).is_err());
    }
}
