//! A time series from a CSV file, read strictly: one sample per row, equally spaced.

use crate::error::PostError;
use railnoise_core::fmt::quote_input;

/// Read one numeric column of a CSV time series. `file` names the input in errors;
/// `column` is a header name or a 1-based number (needed when there are several columns).
///
/// The delimiter is `,`, or `;` / tab when the first data line has those and no comma.
/// A header row is recognised by a cell that is not a number; lines starting with `#` are
/// skipped. Strict: every row has as many fields as the first (a row with more fields is
/// an error naming the line, and a decimal comma is reported as such, not split into two
/// samples); every cell read is a finite number; cells are echoed quoted and escaped, so
/// binary garbage never reaches the terminal. Returns the samples and the column's label.
pub fn read_samples_csv(
    input: &[u8],
    file: &str,
    column: Option<&str>,
) -> Result<(Vec<f64>, String), PostError> {
    let err = |message: String| PostError::Csv {
        file: file.to_string(),
        message,
    };
    if input.contains(&0) {
        return Err(err("binary data (a NUL byte), not a CSV text file".into()));
    }
    let first_line = input
        .split(|&b| b == b'\n')
        .find(|l| !l.is_empty() && l[0] != b'#' && !l.iter().all(u8::is_ascii_whitespace))
        .unwrap_or(&[]);
    let delimiter = if first_line.contains(&b',') {
        b','
    } else if first_line.contains(&b';') {
        b';'
    } else if first_line.contains(&b'\t') {
        b'\t'
    } else {
        b','
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .delimiter(delimiter)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(input);
    let csv_err = |e: csv::Error| {
        let line = e.position().map(|p| p.line()).unwrap_or(0);
        let what = match e.kind() {
            csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
            _ => e.to_string().replace('\n', " "),
        };
        err(format!("line {line}: {what}"))
    };
    let mut records = reader.records();
    let first = match records.next() {
        None => return Err(err("no data rows".into())),
        Some(r) => r.map_err(csv_err)?,
    };
    let width = first.len();
    let is_header = first.iter().any(|c| c.parse::<f64>().is_err());
    let names: Vec<String> = if is_header {
        first.iter().map(str::to_string).collect()
    } else {
        (1..=width).map(|i| i.to_string()).collect()
    };
    let shown: Vec<String> = names.iter().map(|n| quote_input(n)).collect();
    let index = match column {
        Some(name) => match names.iter().position(|n| n == name) {
            Some(i) => i,
            None => match name.parse::<usize>() {
                Ok(i) if (1..=width).contains(&i) => i - 1,
                _ if is_header => {
                    return Err(err(format!(
                        "no column named {}; the header has: {}",
                        quote_input(name),
                        shown.join(", ")
                    )))
                }
                _ => {
                    return Err(err(format!(
                        "the file has no header row and {width} column(s); give --column as a \
                         number 1–{width}"
                    )))
                }
            },
        },
        None if width == 1 => 0,
        None => {
            return Err(err(format!(
                "{width} columns ({}); choose one with --column{}",
                shown.join(", "),
                if delimiter == b',' && !is_header && width == 2 {
                    " (or, if these are decimal commas, write 1.5 rather than 1,5)"
                } else {
                    ""
                }
            )))
        }
    };
    let label = if is_header {
        quote_input(&names[index])
    } else {
        format!("{}", index + 1)
    };
    let mut samples = Vec::new();
    let parse = |record: &csv::StringRecord, samples: &mut Vec<f64>| -> Result<(), PostError> {
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        if record.len() != width {
            let hint = if delimiter == b',' && record.len() > width {
                " (a decimal comma? write 1.5, not 1,5)"
            } else {
                ""
            };
            return Err(err(format!(
                "line {line} has {} field(s), the first row has {width}{hint}",
                record.len()
            )));
        }
        let cell = record.get(index).unwrap_or("");
        match cell.parse::<f64>() {
            Ok(v) if v.is_finite() => {
                samples.push(v);
                Ok(())
            }
            Ok(_) => Err(err(format!(
                "line {line}, column {} ({label}): {} is not a finite number",
                index + 1,
                quote_input(cell)
            ))),
            Err(_) => Err(err(format!(
                "line {line}, column {} ({label}): {} is not a number{}",
                index + 1,
                quote_input(cell),
                if cell.contains(',') {
                    " (a decimal comma? write 1.5, not 1,5)"
                } else {
                    ""
                }
            ))),
        }
    };
    if !is_header {
        parse(&first, &mut samples)?;
    }
    for record in records {
        parse(&record.map_err(csv_err)?, &mut samples)?;
    }
    if samples.is_empty() {
        return Err(err("no data rows after the header".into()));
    }
    Ok((samples, label))
}
