//! Boundary particles chosen among the input's rows by the value of one of its arrays:
//! `NAME=V[,V...]` (e.g. `type=1` or `Type=0,1`), as the command line's `--boundary-where` and
//! the Python package's `boundary_where` take it.
//!
//! ```
//! use sphmoments_core::io::Column;
//! use sphmoments_core::moments::boundary_where::BoundaryWhere;
//! let b = BoundaryWhere::parse("type=1,2").unwrap();
//! assert_eq!(b.name, "type");
//! let column = Column::F64(vec![0.0, 1.0, 2.0, 3.0]);
//! assert_eq!(b.rows(&column), vec![false, true, true, false]);
//! assert!(BoundaryWhere::parse("type").is_err());
//! ```

use crate::error::Error;
use crate::io::Column;

/// `NAME=V[,V...]`: the rows whose array `name` holds one of `values` are boundary particles.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BoundaryWhere {
    /// The array (column) name.
    pub name: String,
    /// The values that mark a boundary row (numbers compare as numbers, other text exactly;
    /// see [`Column::matches`]).
    pub values: Vec<String>,
}

/// A `NAME=V[,V...]` that is not one.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{flag} needs NAME=V[,V...], got `{spec}`")]
pub struct BoundaryWhereError {
    /// The flag or argument name, for the message (filled in by [`BoundaryWhere::parse_for`]).
    pub flag: &'static str,
    /// The text given.
    pub spec: String,
}

impl From<BoundaryWhereError> for Error {
    fn from(e: BoundaryWhereError) -> Self {
        Error::InvalidInput(e.to_string())
    }
}

impl BoundaryWhere {
    /// Parse `NAME=V[,V...]` (name and values non-empty); the message names `boundary_where`.
    pub fn parse(spec: &str) -> Result<Self, BoundaryWhereError> {
        Self::parse_for(spec, "boundary_where")
    }

    /// Parse `NAME=V[,V...]`, the message naming `flag` (e.g. `--boundary-where`).
    pub fn parse_for(spec: &str, flag: &'static str) -> Result<Self, BoundaryWhereError> {
        let (name, values) = spec
            .split_once('=')
            .filter(|(n, v)| !n.is_empty() && !v.is_empty())
            .ok_or_else(|| BoundaryWhereError {
                flag,
                spec: spec.to_string(),
            })?;
        Ok(Self {
            name: name.to_string(),
            values: values.split(',').map(str::to_string).collect(),
        })
    }

    /// For each row of `column`, whether it is a boundary row.
    pub fn rows(&self, column: &Column) -> Vec<bool> {
        (0..column.len())
            .map(|i| column.matches(i, &self.values))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_values_and_bad_specs() {
        let b = BoundaryWhere::parse_for("Type=0,1", "--boundary-where").unwrap();
        assert_eq!((b.name.as_str(), b.values.len()), ("Type", 2));
        for bad in ["", "=1", "type=", "type"] {
            let e = BoundaryWhere::parse_for(bad, "--boundary-where").unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("--boundary-where needs NAME=V[,V...], got `{bad}`")
            );
        }
        let text = Column::Text(vec!["wall".into(), "fluid".into(), "1".into()]);
        let b = BoundaryWhere::parse("kind=wall,1.0").unwrap();
        assert_eq!(b.rows(&text), vec![true, false, true]);
        assert_eq!(b.rows(&Column::U32(vec![1, 0])), vec![true, false]);
    }
}
