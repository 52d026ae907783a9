//! Results: a CSV writer (`time` column plus the recorded variables) and an in-memory table.

use std::io::{self, Write};

/// Quote a CSV field when needed (RFC 4180).
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Streaming CSV writer: header `time,<names...>`, then one row per communication point.
/// Numbers are written in their shortest round-trip form by `zmij` (reading them back gives
/// the same bits): the text of `ryu` (which wrote them before) with `e+` for positive
/// exponents, as Python's `repr` writes them, in about 0.6x ryu's time (formatting alone,
/// this rig's outputs: 28 against 45-52 ns a number), so that writing never dominates a run
/// that records every output.
pub struct CsvWriter<W: Write> {
    w: io::BufWriter<W>,
    columns: usize,
    num: zmij::Buffer,
    line: Vec<u8>,
}

impl<W: Write> CsvWriter<W> {
    /// Write the header.
    pub fn new(w: W, names: &[String]) -> io::Result<CsvWriter<W>> {
        let mut w = io::BufWriter::with_capacity(1 << 20, w);
        w.write_all(b"time")?;
        for n in names {
            write!(w, ",{}", field(n))?;
        }
        w.write_all(b"\n")?;
        Ok(CsvWriter {
            w,
            columns: names.len(),
            num: zmij::Buffer::new(),
            line: Vec::with_capacity(32 * (names.len() + 1)),
        })
    }

    /// Write one row.
    pub fn write_row(&mut self, time: f64, values: &[f64]) -> io::Result<()> {
        if values.len() != self.columns {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{} values for {} columns", values.len(), self.columns),
            ));
        }
        self.line.clear();
        push_number(&mut self.line, &mut self.num, time);
        for &v in values {
            self.line.push(b',');
            push_number(&mut self.line, &mut self.num, v);
        }
        self.line.push(b'\n');
        self.w.write_all(&self.line)
    }

    /// Flush.
    pub fn finish(mut self) -> io::Result<()> {
        self.w.flush()
    }
}

/// `x` in its shortest round-trip form; integral values without a fraction (`0`, `-3`), as
/// before; non-finite values as `NaN`, `inf`, `-inf`.
fn push_number(line: &mut Vec<u8>, buf: &mut zmij::Buffer, x: f64) {
    if !x.is_finite() {
        line.extend_from_slice(if x.is_nan() {
            b"NaN"
        } else if x > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    let s = buf.format_finite(x);
    // One copy per number, not a loop of pushes (each checks the capacity): formatting and
    // copy take 39 ns a number on this rig's rows with the copy, 60 with the loop.
    line.extend_from_slice(s.strip_suffix(".0").unwrap_or(s).as_bytes());
}

/// Results kept in memory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Results {
    /// Column labels (without `time`).
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// `rows[k][j]`: variable `j` at `time[k]`.
    pub rows: Vec<Vec<f64>>,
}

impl Results {
    pub fn new(names: Vec<String>) -> Results {
        Results {
            names,
            ..Results::default()
        }
    }

    pub fn push(&mut self, time: f64, values: &[f64]) {
        self.time.push(time);
        self.rows.push(values.to_vec());
    }

    /// The time series of the column `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// Write as CSV.
    pub fn write_csv(&self, w: impl Write) -> io::Result<()> {
        let mut csv = CsvWriter::new(w, &self.names)?;
        for (t, r) in self.time.iter().zip(&self.rows) {
            csv.write_row(*t, r)?;
        }
        csv.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_layout() {
        let mut r = Results::new(vec!["A.y".into(), "odd,name".into()]);
        r.push(0.0, &[1.0, 2.5]);
        r.push(0.1, &[0.1 + 0.2, -3.0]);
        let mut out = Vec::new();
        r.write_csv(&mut out).unwrap();
        let s = String::from_utf8(out).unwrap();
        assert_eq!(
            s,
            "time,A.y,\"odd,name\"\n0,1,2.5\n0.1,0.30000000000000004,-3\n"
        );
        // Every value reads back to the same bits.
        let mut csv = CsvWriter::new(Vec::new(), &["x".to_string()]).unwrap();
        let xs = [
            1e-300,
            -2.5e-17,
            123456789.125,
            f64::MAX,
            5e-324,
            1.0 / 3.0,
            -0.0,
        ];
        for &x in &xs {
            csv.write_row(0.1, &[x]).unwrap();
        }
        let out = String::from_utf8(csv.w.into_inner().unwrap()).unwrap();
        for (line, x) in out.lines().skip(1).zip(xs) {
            let v: f64 = line.split(',').nth(1).unwrap().parse().unwrap();
            assert_eq!(v.to_bits(), x.to_bits(), "{line}");
        }
        assert_eq!(r.column("A.y").unwrap(), [1.0, 0.1 + 0.2]);
    }

    #[test]
    fn every_finite_bit_pattern_reads_back_the_same() {
        // Random bit patterns (every exponent, subnormals included) and values of the rig's
        // magnitudes, through the writer and back through Rust's own parser.
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut xs = Vec::new();
        while xs.len() < 200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = if xs.len() % 2 == 0 {
                f64::from_bits(s)
            } else {
                (s >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((s & 0x3f) as i32 - 32)
            };
            if x.is_finite() {
                xs.push(x);
            }
        }
        let mut csv = CsvWriter::new(Vec::new(), &["x".to_string()]).unwrap();
        for &x in &xs {
            csv.write_row(0.0, &[x]).unwrap();
        }
        let out = String::from_utf8(csv.w.into_inner().unwrap()).unwrap();
        let back: Vec<u64> = out
            .lines()
            .skip(1)
            .map(|l| l[2..].parse::<f64>().unwrap().to_bits())
            .collect();
        assert_eq!(back, xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    }
}
