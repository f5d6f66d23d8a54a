//! The tables' machinery: a [`Field`] is one named number of a scenario (its
//! group, range, slider, unit, doc, accessors), and a [`FieldId`] is the typed
//! handle by which code names one.

use serde::Serialize;

use super::params::{Allowed, Range};

/// Where a number belongs: its group in the side panel and its tab in the
/// phone drawer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Group {
    /// The plate: its shape, size, blade and mass.
    Body,
    /// The internal mass and its spring.
    Mass,
    /// The fluid around the body.
    Fluid,
    /// The state at t = 0.
    Initial,
    /// The actuator that drives the mass.
    Drive,
    /// The internal rotor and its motor.
    Rotor,
}

/// One named number of a scenario: its name (as in the scenario file, the link and
/// MODEL.md), its group, what it accepts, the range its slider offers, its unit and
/// a one-line doc, and how to read and write it. The tables ([`PARAMS`](super::params::PARAMS), the
/// initial conditions' `INITIAL`, the actuator's `WN`) are the one list of these
/// names: sliders, drawer tabs, link keys, "what if" nudges, validation and
/// `sleigh params` go through them, and code names an entry by its handle
/// ([`FieldId`], e.g. [`ALPHA`](super::params::ALPHA)), never by a string.
pub struct Field<T: 'static> {
    pub meta: Meta,
    pub get: fn(&T) -> f64,
    pub set: fn(&mut T, f64),
}

/// What a table entry says of its number, whatever its table: what code that
/// handles any scenario number ([`crate::sim::scenario::target::Target`]) reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Meta {
    pub name: &'static str,
    /// What its slider says (the name, or e.g. `r0` for the initial r).
    pub label: &'static str,
    pub group: Group,
    pub allowed: Allowed,
    /// The slider's range (the number field beside it accepts all of `allowed`);
    /// `None`: no slider (the initial pose).
    pub slider: Option<Range>,
    /// Whether the slider is logarithmic.
    pub log: bool,
    pub unit: &'static str,
    pub doc: &'static str,
}

/// A field reads as its description: `f.name`, `f.allowed`.
impl<T> std::ops::Deref for Field<T> {
    type Target = Meta;

    fn deref(&self) -> &Meta {
        &self.meta
    }
}

impl<T> Field<T> {
    /// Checks the field's value in `of`, naming it `prefix.name`.
    pub fn validate(&self, of: &T, prefix: &str) -> Result<(), crate::sim::FieldError> {
        self.allowed
            .check((self.get)(of))
            .map_err(|message| crate::sim::FieldError::new(format!("{prefix}.{}", self.name), message))
    }
}

/// A table entry: `field!(Params, Body, A, Positive, (0.1, 5.0), "length", "…")`;
/// the name is the struct field's, so the two cannot drift apart.
macro_rules! field {
    ($T:ty, $group:ident, $name:ident, $allowed:expr, $slider:expr, $unit:expr, $doc:expr) => {
        $crate::sim::model::field::field!($T, $group, $name as stringify!($name), $allowed, $slider, $unit, $doc)
    };
    ($T:ty, $group:ident, $name:ident as $label:expr, $allowed:expr, $slider:expr, $unit:expr, $doc:expr) => {
        $crate::sim::model::field::Field::<$T> {
            meta: $crate::sim::model::field::Meta {
                name: stringify!($name),
                label: $label,
                group: $crate::sim::model::field::Group::$group,
                allowed: $allowed,
                slider: $slider,
                log: false,
                unit: $unit,
                doc: $doc,
            },
            get: |p| p.$name,
            set: |p, v| p.$name = v,
        }
    };
}
pub(crate) use field;

/// An entry of a table of [`Field`]s by its place: the typed handle code uses
/// instead of a name. [`FieldId::named`] in a `const` turns a name outside the
/// table into a compile error; [`FieldId::by_name`] resolves a name read from a
/// link or a file once, or says there is none.
pub struct FieldId<T: 'static> {
    table: &'static [Field<T>],
    index: usize,
}

impl<T> FieldId<T> {
    /// The entry called `name` (its file and link name). Panics, which in a
    /// `const` is a compile error, when the table has none.
    pub const fn named(table: &'static [Field<T>], name: &str) -> Self {
        let mut index = 0;
        while index < table.len() {
            if same(table[index].meta.name, name) {
                return FieldId { table, index };
            }
            index += 1;
        }
        panic!("no field of that name in the table");
    }

    pub fn by_name(table: &'static [Field<T>], name: &str) -> Option<Self> {
        table.iter().position(|f| f.name == name).map(|index| FieldId { table, index })
    }

    /// Every entry of `table`, in its order.
    pub fn every(table: &'static [Field<T>]) -> impl Iterator<Item = Self> {
        (0..table.len()).map(move |index| FieldId { table, index })
    }

    pub fn field(self) -> &'static Field<T> {
        &self.table[self.index]
    }

    pub fn name(self) -> &'static str {
        self.field().name
    }

    pub fn group(self) -> Group {
        self.field().group
    }
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

impl<T> Clone for FieldId<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for FieldId<T> {}

impl<T> PartialEq for FieldId<T> {
    fn eq(&self, other: &Self) -> bool {
        // One table per type: the place says which entry (a `const` table's
        // address may differ between uses, so it is no identity).
        self.index == other.index
    }
}

impl<T> Eq for FieldId<T> {}

impl<T> std::fmt::Debug for FieldId<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl<T> Serialize for FieldId<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}
