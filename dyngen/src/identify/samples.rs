//! Samples as CSV: the header, a streaming reader with positions in its messages, and the
//! writer.

use super::Sample;
use crate::error::{Diagnostic, Error, Pos, Result};
use std::io::BufRead;

/// The expected CSV header for an `n`-joint robot: `q1..qn,qd1..qdn,qdd1..qddn,tau1..taun`.
pub fn csv_header(n: usize) -> Vec<String> {
    ["q", "qd", "qdd", "tau"]
        .iter()
        .flat_map(|p| (1..=n).map(move |i| format!("{p}{i}")))
        .collect()
}

/// The CSV header of a free-flyer with `n` joints (Pinocchio's conventions, the names of
/// `simulate --floating`): the base's `x, y, z, qx, qy, qz, qw` and `q1..qn`; the base's
/// `vx, vy, vz, wx, wy, wz` (base frame) and `qd1..qdn`; their derivatives `vxd, …, wzd` and
/// `qdd1..qddn`; the base wrench `fx, fy, fz, mx, my, mz` (base frame, moment about its
/// origin) and `tau1..taun`.
pub fn csv_header_floating(n: usize) -> Vec<String> {
    let joints = |p: &'static str| (1..=n).map(move |i| format!("{p}{i}"));
    let base = |names: [&str; 6], suffix: &str| names.map(|b| format!("{b}{suffix}"));
    let v = ["vx", "vy", "vz", "wx", "wy", "wz"];
    ["x", "y", "z", "qx", "qy", "qz", "qw"]
        .map(String::from)
        .into_iter()
        .chain(joints("q"))
        .chain(base(v, ""))
        .chain(joints("qd"))
        .chain(base(v, "d"))
        .chain(joints("qdd"))
        .chain(base(["fx", "fy", "fz", "mx", "my", "mz"], ""))
        .chain(joints("tau"))
        .collect()
}

fn to_u32(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

/// Splits a line on `,`, giving each cell trimmed with its 1-based column (in characters).
fn cells(line: &str) -> Vec<(u32, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for cell in line.split(',') {
        let lead = cell.len() - cell.trim_start().len();
        let col = line[..start + lead].chars().count() + 1;
        out.push((to_u32(col), cell.trim()));
        start += cell.len() + 1;
    }
    out
}

/// Reads samples from CSV text (`file_label` names it in messages). The first line must be
/// exactly the header `q1..qn,qd1..qdn,qdd1..qddn,tau1..taun` (whitespace around names is
/// allowed); every other non-blank line holds 4n finite numbers separated by `,`.
///
/// # Errors
/// [`Error::Input`] with file:line:col for a wrong header (the message shows the expected
/// one), a row with the wrong number of cells, or a cell that is not a finite number;
/// [`Error::Request`] for `n = 0`.
pub fn read_samples_csv(file_label: &str, text: &str, n: usize) -> Result<Vec<Sample>, Error> {
    SampleReader::new(file_label, text.as_bytes(), n)?.collect()
}

/// The samples of a CSV file as they are read, one line at a time (the format and errors of
/// [`read_samples_csv`]): an iterator of `Result<Sample>` that ends after the first error.
#[derive(Debug)]
pub struct SampleReader<R> {
    label: String,
    input: R,
    n: usize,
    /// The sizes of q, q̇, q̈ and τ.
    widths: [usize; 4],
    floating: bool,
    expected: Vec<String>,
    expected_line: String,
    buf: String,
    lno: usize,
    done: bool,
}

impl<R: BufRead> SampleReader<R> {
    /// Reads and checks the header line.
    ///
    /// # Errors
    /// As [`read_samples_csv`] for the header; [`Error::Input`] for a file that cannot be
    /// read or is not UTF-8 text.
    pub fn new(file_label: &str, input: R, n: usize) -> Result<SampleReader<R>> {
        if n == 0 {
            return Err(Error::Request(
                "a robot without joints has no samples".to_string(),
            ));
        }
        Self::with_header(file_label, input, n, csv_header(n), [n; 4], false)
    }

    /// The samples of a free-flyer with `n` joints: the header [`csv_header_floating`], each
    /// row q (7 + n values), v, v̇ and τ (6 + n each).
    ///
    /// # Errors
    /// As [`SampleReader::new`].
    pub fn floating(file_label: &str, input: R, n: usize) -> Result<SampleReader<R>> {
        let (nq, nv) = (7 + n, 6 + n);
        let widths = [nq, nv, nv, nv];
        Self::with_header(file_label, input, n, csv_header_floating(n), widths, true)
    }

    fn with_header(
        file_label: &str,
        input: R,
        n: usize,
        expected: Vec<String>,
        widths: [usize; 4],
        floating: bool,
    ) -> Result<SampleReader<R>> {
        let expected_line = expected.join(",");
        let mut rd = SampleReader {
            label: file_label.to_string(),
            input,
            n,
            widths,
            floating,
            expected,
            expected_line,
            buf: String::new(),
            lno: 0,
            done: false,
        };
        if !rd.next_line()? {
            return Err(
                Diagnostic::file(file_label, "the file is empty; expected a CSV header")
                    .with_hint(format!("the first line must be `{}`", rd.expected_line))
                    .into(),
            );
        }
        rd.check_header()?;
        Ok(rd)
    }

    /// Reads the next line into `buf` without its line ending; false at the end.
    fn next_line(&mut self) -> Result<bool> {
        self.buf.clear();
        self.lno += 1;
        match self.input.read_line(&mut self.buf) {
            Ok(0) => Ok(false),
            Ok(_) => {
                if self.buf.ends_with('\n') {
                    self.buf.pop();
                    if self.buf.ends_with('\r') {
                        self.buf.pop();
                    }
                }
                if self.lno == 1 && self.buf.starts_with('\u{feff}') {
                    self.buf.drain(..'\u{feff}'.len_utf8());
                }
                Ok(true)
            }
            Err(e) => {
                let msg = if e.kind() == std::io::ErrorKind::InvalidData {
                    "this line is not valid UTF-8 text".to_string()
                } else {
                    format!("cannot read this line: {e}")
                };
                Err(
                    Diagnostic::at(&self.label, Pos::new(to_u32(self.lno), 1), msg)
                        .with_hint("the samples file must be CSV text")
                        .into(),
                )
            }
        }
    }

    fn check_header(&self) -> Result<()> {
        let (header, expected, n) = (&self.buf, &self.expected, self.n);
        let head = cells(header);
        let mismatch = (0..expected.len().max(head.len()))
            .find(|&i| head.get(i).map(|c| c.1) != expected.get(i).map(String::as_str));
        let Some(i) = mismatch else {
            return Ok(());
        };
        let col = match head.get(i) {
            Some((c, _)) => *c,
            None => to_u32(header.chars().count() + 1),
        };
        let what = match (head.get(i), expected.get(i)) {
            (Some((_, got)), Some(want)) => format!("column {} is `{got}`, not `{want}`", i + 1),
            (None, Some(want)) => format!("column {} (`{want}`) is missing", i + 1),
            (Some((_, got)), None) => format!("unexpected extra column `{got}`"),
            (None, None) => String::new(),
        };
        Err(Diagnostic::at(
            &self.label,
            Pos::new(1, col),
            format!(
                "wrong CSV header for a {}{n}-joint robot: {what}; expected header `{}`",
                if self.floating { "free-flying " } else { "" },
                self.expected_line
            ),
        )
        .with_hint("the first line names the columns, separated by commas, in exactly this order")
        .into())
    }

    /// The sample on the current line (not blank).
    fn parse_row(&self) -> Result<Sample> {
        let line = self.buf.as_str();
        let all: usize = self.widths.iter().sum();
        let lno = to_u32(self.lno);
        let mut vals = Vec::with_capacity(all);
        let mut count = 0;
        let mut bad = None;
        for cell in line.split(',') {
            if count < all && bad.is_none() {
                match cell.trim().parse::<f64>() {
                    Ok(x) if x.is_finite() => vals.push(x),
                    _ => bad = Some(count),
                }
            }
            count += 1;
        }
        if count != all {
            // Positions are worked out only for an error (they cost a pass over the line).
            let row = cells(line);
            let col = match row.get(all) {
                Some((c, _)) => *c,
                None => to_u32(line.trim_end().chars().count() + 1),
            };
            return Err(Diagnostic::at(
                &self.label,
                Pos::new(lno, col),
                format!("this row has {count} cells but the header has {all}"),
            )
            .with_hint(format!(
                "each row holds the values of `{}`",
                self.expected_line
            ))
            .into());
        }
        if let Some(j) = bad {
            let (col, cell) = cells(line)[j];
            let what = if cell.parse::<f64>().is_ok() {
                "is not a finite number"
            } else {
                "is not a number"
            };
            return Err(Diagnostic::at(
                &self.label,
                Pos::new(lno, col),
                format!("`{cell}` (column `{}`) {what}", self.expected[j]),
            )
            .with_hint("every value must be a finite decimal number such as -0.25 or 1.5e-3")
            .into());
        }
        let [a, b, c, _] = self.widths;
        Ok(Sample {
            q: vals[..a].to_vec(),
            qd: vals[a..a + b].to_vec(),
            qdd: vals[a + b..a + b + c].to_vec(),
            tau: vals[a + b + c..].to_vec(),
        })
    }
}

impl<R: BufRead> Iterator for SampleReader<R> {
    type Item = Result<Sample>;

    fn next(&mut self) -> Option<Result<Sample>> {
        if self.done {
            return None;
        }
        loop {
            match self.next_line() {
                Ok(false) => {
                    self.done = true;
                    return None;
                }
                Ok(true) if self.buf.trim().is_empty() => continue,
                Ok(true) => {
                    let s = self.parse_row();
                    self.done = s.is_err();
                    return Some(s);
                }
                Err(e) => {
                    self.done = true;
                    return Some(Err(e));
                }
            }
        }
    }
}

/// Writes samples as CSV with the header of [`read_samples_csv`]; numbers are written with
/// f64 `Display`, which reads back to the same value. A vector shorter than `n` is padded
/// with `NaN` (which [`read_samples_csv`] rejects); extra entries are dropped.
pub fn write_samples_csv(samples: &[Sample], n: usize) -> String {
    write_csv(samples, &csv_header(n), [n; 4])
}

/// [`write_samples_csv`] for a free-flyer with `n` joints: the header
/// [`csv_header_floating`], q of 7 + n values, v, v̇ and τ of 6 + n.
pub fn write_samples_csv_floating(samples: &[Sample], n: usize) -> String {
    let (nq, nv) = (7 + n, 6 + n);
    write_csv(samples, &csv_header_floating(n), [nq, nv, nv, nv])
}

fn write_csv(samples: &[Sample], header: &[String], widths: [usize; 4]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for smp in samples {
        let mut first = true;
        for (v, n) in [&smp.q, &smp.qd, &smp.qdd, &smp.tau]
            .into_iter()
            .zip(widths)
        {
            for i in 0..n {
                if !first {
                    s.push(',');
                }
                first = false;
                let x = v.get(i).copied().unwrap_or(f64::NAN);
                s.push_str(&x.to_string());
            }
        }
        s.push('\n');
    }
    s
}
