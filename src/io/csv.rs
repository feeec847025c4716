//! CSV, the one reader and writer: [`Table`] writes a header with units (`hip_x [m]`) and rows of numbers or
//! text, numbers in Rust's shortest round-trip form; [`parse`] reads a numeric table (the papers' tables, states
//! files, the results a co-simulation master writes).

use super::error::IoError;
use std::fmt::Write;

/// One cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A number, written in Rust's shortest round-trip form.
    Num(f64),
    /// Text (written as is; must not contain commas or newlines).
    Text(String),
}

impl From<f64> for Cell {
    fn from(v: f64) -> Self {
        Cell::Num(v)
    }
}

impl From<&str> for Cell {
    fn from(v: &str) -> Self {
        Cell::Text(v.into())
    }
}

/// A CSV table built column-header first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names, units in brackets.
    pub header: Vec<String>,
    /// Rows; each as long as the header.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// Table with the given header.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row; panics when its length differs from the header's (a contract violation).
    pub fn push(&mut self, row: Vec<Cell>) {
        assert_eq!(
            row.len(),
            self.header.len(),
            "row has {} cells, header {}",
            row.len(),
            self.header.len()
        );
        self.rows.push(row);
    }

    /// CSV text.
    pub fn to_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for r in &self.rows {
            for (i, c) in r.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                match c {
                    Cell::Num(v) => {
                        let _ = write!(s, "{v}");
                    }
                    Cell::Text(t) => s.push_str(t),
                }
            }
            s.push('\n');
        }
        s
    }
}

/// A numeric table read by [`parse`]: header names as written (units included) and rows of `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct NumTable {
    /// Column names as written in the header, trimmed.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
    /// Name of the source in error messages.
    pub file: String,
}

/// `name` without a trailing unit in brackets: `zmp_x [m]` → `zmp_x`.
pub fn strip_unit(name: &str) -> &str {
    name.split(" [").next().unwrap_or(name).trim()
}

impl NumTable {
    /// Index of column `name`: the header name as written, or without its unit.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .or_else(|| self.header.iter().position(|h| strip_unit(h) == name))
    }

    /// All values of column `name` (see [`NumTable::col`]).
    pub fn values(&self, name: &str) -> Result<Vec<f64>, IoError> {
        let c = self.col(name).ok_or_else(|| IoError::MissingColumn {
            file: self.file.clone(),
            name: name.to_string(),
            have: self.header.join(","),
        })?;
        Ok(self.rows.iter().map(|r| r[c]).collect())
    }
}

/// A CSV read as text by [`parse_text`]: header names and rows of fields, as written (trimmed).
#[derive(Debug, Clone, PartialEq)]
pub struct TextTable {
    /// Column names as written in the header, trimmed.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<String>>,
    /// Line number (from 1) of each row in the text.
    pub lines: Vec<usize>,
    /// Name of the source in error messages.
    pub file: String,
}

impl TextTable {
    /// The field of column `name` (as written, or without its unit) in row `row`.
    pub fn get(&self, row: usize, name: &str) -> Result<&str, IoError> {
        let c = self
            .header
            .iter()
            .position(|h| h == name || strip_unit(h) == name)
            .ok_or_else(|| IoError::MissingColumn {
                file: self.file.clone(),
                name: name.to_string(),
                have: self.header.join(","),
            })?;
        Ok(&self.rows[row][c])
    }

    /// The field of column `name` in row `row` as a number; an empty field is `None`.
    pub fn num(&self, row: usize, name: &str) -> Result<Option<f64>, IoError> {
        let f = self.get(row, name)?;
        if f.is_empty() {
            return Ok(None);
        }
        number(f).map(Some).ok_or_else(|| IoError::NotANumber {
            file: self.file.clone(),
            line: self.lines[row],
            column: name.to_string(),
            text: f.to_string(),
        })
    }
}

/// A number as CSV files here write it; `True` / `False` (as Python writes booleans) are 1 / 0.
fn number(f: &str) -> Option<f64> {
    match f {
        "True" => Some(1.0),
        "False" => Some(0.0),
        x => x.parse::<f64>().ok(),
    }
}

/// Parses a CSV as text: comma-separated (no quoting), one header row, fields trimmed, `#` comment lines and
/// blank lines skipped. `file` names the source in errors, which give the line number in the text.
pub fn parse_text(text: &str, file: &str) -> Result<TextTable, IoError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#')
    });
    let (_, head) = lines.next().ok_or_else(|| IoError::EmptyCsv {
        file: file.to_string(),
    })?;
    let split = |l: &str| -> Vec<String> { l.split(',').map(|s| s.trim().to_string()).collect() };
    let header = split(head);
    let mut t = TextTable {
        header,
        rows: Vec::new(),
        lines: Vec::new(),
        file: file.to_string(),
    };
    for (ln, l) in lines {
        let fields = split(l);
        if fields.len() != t.header.len() {
            return Err(IoError::FieldCount {
                file: file.to_string(),
                line: ln + 1,
                fields: fields.len(),
                header: t.header.len(),
            });
        }
        t.rows.push(fields);
        t.lines.push(ln + 1);
    }
    Ok(t)
}

/// Parses a numeric CSV ([`parse_text`], then every field a number; `True` / `False` read as 1 / 0).
pub fn parse(text: &str, file: &str) -> Result<NumTable, IoError> {
    let t = parse_text(text, file)?;
    let mut rows = Vec::with_capacity(t.rows.len());
    for (r, ln) in t.rows.iter().zip(&t.lines) {
        let row = r
            .iter()
            .zip(&t.header)
            .map(|(f, h)| {
                number(f).ok_or_else(|| IoError::NotANumber {
                    file: file.to_string(),
                    line: *ln,
                    column: h.clone(),
                    text: f.clone(),
                })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        rows.push(row);
    }
    Ok(NumTable {
        header: t.header,
        rows,
        file: t.file,
    })
}

/// Reads a CSV file as text ([`parse_text`]).
pub fn read_text(path: &std::path::Path) -> Result<TextTable, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::file(path, e))?;
    parse_text(&text, &path.display().to_string())
}

/// Reads and parses a numeric CSV file ([`parse`]).
pub fn read(path: &std::path::Path) -> Result<NumTable, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::file(path, e))?;
    parse(&text, &path.display().to_string())
}

/// CSV text of a numeric table: the header, then rows in Rust's shortest round-trip form.
pub fn numeric_csv(header: &[String], rows: &[Vec<f64>]) -> String {
    let mut t = Table::new(header.iter().cloned());
    for r in rows {
        t.push(r.iter().map(|v| Cell::Num(*v)).collect());
    }
    t.to_csv()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_numbers_read_back_exactly() {
        let rows = vec![vec![0.1, -2.5e-13, 1.0 / 3.0], vec![f64::MAX, 0.0, -0.0]];
        let header: Vec<String> = ["a [m]", "b", "c [N*m]"].map(String::from).to_vec();
        let t = parse(&numeric_csv(&header, &rows), "t.csv").unwrap();
        assert_eq!(t.rows, rows);
        assert_eq!(t.values("c").unwrap(), vec![1.0 / 3.0, -0.0]);
        assert_eq!(t.col("a [m]"), Some(0));
    }

    #[test]
    fn errors_name_the_line_and_the_column() {
        let text = "# comment\nx,y\n\n1,2\n3,four\n";
        match parse(text, "f.csv") {
            Err(IoError::NotANumber { line, column, .. }) => {
                assert_eq!((line, column.as_str()), (5, "y"))
            }
            other => panic!("{other:?}"),
        }
        match parse("x,y\n1,2,3\n", "g.csv") {
            Err(IoError::FieldCount {
                line,
                fields,
                header,
                ..
            }) => assert_eq!((line, fields, header), (2, 3, 2)),
            other => panic!("{other:?}"),
        }
        let t = parse_text("k,v\nwall,\n", "h.csv").unwrap();
        assert_eq!(t.num(0, "v").unwrap(), None);
        assert!(matches!(t.get(0, "w"), Err(IoError::MissingColumn { .. })));
        assert_eq!(
            parse("x\nTrue\nFalse\n", "b.csv").unwrap().rows,
            vec![vec![1.0], vec![0.0]]
        );
    }
}
