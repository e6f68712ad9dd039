//! One way for an experiment to hand over its results: a report that knows its files. Every
//! experiment (`table1`, `tradeoff`, `ablation`) returns a report, and `write(dir)` writes its
//! Markdown, CSV, JSON and pictures there, so the command line only chooses the folder.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

pub trait Report {
    /// Writes the report's files into `dir` (created if missing) and returns their paths.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>>;
}

/// Writes `text` to `dir/name`, with the path in the error.
pub(crate) fn write_text(dir: &Path, name: &str, text: &str) -> Result<PathBuf> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|source| Error::Io { path: path.clone(), source })?;
    Ok(path)
}

/// A Markdown table built a row at a time: `| a | b |` lines under a `|---|---|` rule, so that
/// each report writes its cells and no report its pipes.
pub struct MarkdownTable {
    text: String,
    columns: usize,
}

impl MarkdownTable {
    /// A table with these column names. An unnamed column's header cell is `| |`.
    pub fn new<S: AsRef<str>>(header: impl IntoIterator<Item = S>) -> MarkdownTable {
        let mut text = String::from("|");
        let mut columns = 0;
        for name in header {
            let name = name.as_ref();
            text.push_str(if name.is_empty() { " |" } else { " " });
            if !name.is_empty() {
                text.push_str(name);
                text.push_str(" |");
            }
            columns += 1;
        }
        text.push_str("\n|");
        text.push_str(&"---|".repeat(columns));
        text.push('\n');
        MarkdownTable { text, columns }
    }

    /// Appends a row of cells (as many as the header has columns, or fewer).
    pub fn row<S: std::fmt::Display>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.text.push('|');
        let mut n = 0;
        for cell in cells {
            self.text.push_str(&format!(" {cell} |"));
            n += 1;
        }
        debug_assert!(n <= self.columns, "a row of {n} cells in a table of {} columns", self.columns);
        self.text.push('\n');
    }

    /// The table's text, each line ending in a newline.
    pub fn finish(self) -> String {
        self.text
    }
}

/// The CSV of `rows`: a header of their field names, then one record a row, each line ending in
/// `\n`. Numbers that a report rounds are [`Fixed`] fields, so the rounding is in the row type.
pub fn csv_text<R: serde::Serialize>(rows: impl IntoIterator<Item = R>) -> Result<String> {
    let mut writer = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    for row in rows {
        writer.serialize(row).map_err(|e| Error::Other(format!("writing a CSV row: {e}")))?;
    }
    let bytes = writer.into_inner().map_err(|e| Error::Other(format!("writing a CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| Error::Other(format!("a CSV that is not UTF-8: {e}")))
}

/// A number written with `D` decimals (`{:.D}`; infinity as `inf`), as a CSV field.
#[derive(Clone, Copy, Debug)]
pub struct Fixed<const D: usize>(pub f64);

impl<const D: usize> serde::Serialize for Fixed<D> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        serializer.collect_str(&format_args!("{:.*}", D, self.0))
    }
}

/// A value written as its `Display` shows it (an `f32` radius as `0.5`, not a float's shortest
/// round trip), as a CSV field.
#[derive(Clone, Copy, Debug)]
pub struct Shown<T>(pub T);

impl<T: std::fmt::Display> serde::Serialize for Shown<T> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        serializer.collect_str(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_markdown_table_is_a_header_a_rule_and_rows() {
        let mut table = MarkdownTable::new(["k", "ms", ""]);
        table.row(["5".to_string(), format!("{:.1}", 2.26), "★".into()]);
        table.row(["7", "3.0", ""]);
        assert_eq!(table.finish(), "| k | ms | |\n|---|---|---|\n| 5 | 2.3 | ★ |\n| 7 | 3.0 |  |\n");
    }

    #[test]
    fn csv_rows_keep_their_field_order_and_rounding() {
        #[derive(serde::Serialize)]
        struct Row {
            technique: crate::ao::technique::Technique,
            ms: Fixed<3>,
            psnr: Fixed<2>,
            radius: Shown<f32>,
            own: Option<Fixed<6>>,
            visible: bool,
        }
        let rows = [
            Row { technique: crate::ao::technique::Technique::Vo, ms: Fixed(1.23456), psnr: Fixed(f64::INFINITY), radius: Shown(1.0), own: None, visible: true },
            Row { technique: crate::ao::technique::Technique::Gtao, ms: Fixed(2.0), psnr: Fixed(35.5), radius: Shown(0.5), own: Some(Fixed(0.1)), visible: false },
        ];
        let text = csv_text(&rows).expect("csv");
        assert_eq!(text, "technique,ms,psnr,radius,own,visible\nvo,1.235,inf,1,,true\ngtao,2.000,35.50,0.5,0.100000,false\n");
    }
}
