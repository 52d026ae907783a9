//! Input signals from a table, such as the FMI cross-check's `<Model>_in.csv`: a `time`
//! column, then one column per input (named `p_mic[3]` or `Instance.p_mic[3]`). At every
//! communication point each input gets the table's value at that time: the row's own
//! values where the time is a row's (the last row of equal times: the value after an
//! event), linear interpolation between rows, the first or last row held outside the
//! table. This is what fmpy's `Input` does, so both masters feed an FMU the same numbers.

use super::error::{Error, Result};
use std::path::Path;

/// A table of input signals.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InputTable {
    /// Column names after the time column.
    pub names: Vec<String>,
    /// Sample times, non-decreasing.
    pub time: Vec<f64>,
    /// `rows[k][j]`: input `j` at `time[k]`.
    pub rows: Vec<Vec<f64>>,
}

/// Splits one CSV line into fields, removing RFC 4180 quotes.
fn fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out.into_iter().map(|f| f.trim().to_string()).collect()
}

impl InputTable {
    /// Reads a CSV file.
    pub fn read_csv(path: &Path) -> Result<InputTable> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::io(format!("cannot read input file {}", path.display()), e))?;
        InputTable::parse_csv(&text, &path.display().to_string())
    }

    /// Parses CSV text; `what` names it in messages.
    pub fn parse_csv(text: &str, what: &str) -> Result<InputTable> {
        let bad =
            |line: usize, m: String| Error::Config(format!("input file {what}: line {line}: {m}"));
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| Error::Config(format!("input file {what} is empty")))?;
        let names: Vec<String> = fields(header).into_iter().skip(1).collect();
        if names.is_empty() {
            return Err(bad(1, "no input column after the time column".to_string()));
        }
        if let Some(n) = names.iter().find(|n| n.is_empty()) {
            return Err(bad(1, format!("an empty column name ('{n}')")));
        }
        let mut table = InputTable {
            names,
            ..InputTable::default()
        };
        for (no, line) in lines {
            let f = fields(line);
            if f.len() != table.names.len() + 1 {
                return Err(bad(
                    no,
                    format!(
                        "{} fields, the header has {}",
                        f.len(),
                        table.names.len() + 1
                    ),
                ));
            }
            let nums = f
                .iter()
                .map(|x| {
                    x.parse::<f64>()
                        .map_err(|_| bad(no, format!("'{x}' is not a number")))
                })
                .collect::<Result<Vec<f64>>>()?;
            let t = nums[0];
            if !t.is_finite() {
                return Err(bad(no, format!("time {t} is not finite")));
            }
            if table.time.last().is_some_and(|&prev| t < prev) {
                return Err(bad(
                    no,
                    format!("time {t} is before the previous row's (times must not decrease)"),
                ));
            }
            table.time.push(t);
            table.rows.push(nums[1..].to_vec());
        }
        if table.time.is_empty() {
            return Err(Error::Config(format!("input file {what} has no data rows")));
        }
        Ok(table)
    }

    /// The inputs at time `t` into `out` (one value per column).
    pub fn values_at(&self, t: f64, out: &mut [f64]) {
        let n = self.time.len();
        let i = self.time.partition_point(|&x| x < t);
        if i == n {
            out.copy_from_slice(&self.rows[n - 1]);
            return;
        }
        if self.time[i] == t {
            let mut j = i;
            while j + 1 < n && self.time[j + 1] == t {
                j += 1;
            }
            out.copy_from_slice(&self.rows[j]);
            return;
        }
        if i == 0 {
            out.copy_from_slice(&self.rows[0]);
            return;
        }
        let (t0, t1) = (self.time[i - 1], self.time[i]);
        // fmpy's weights, so that interpolated values agree to the bit.
        let w0 = (t1 - t) / (t1 - t0);
        let w1 = 1.0 - w0;
        for ((o, a), b) in out.iter_mut().zip(&self.rows[i - 1]).zip(&self.rows[i]) {
            *o = w0 * a + w1 * b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_quoted_headers_and_interpolates_like_fmpy() {
        let t = InputTable::parse_csv(
            "\"time\",\"u\",v\n0,1,10\n1,3,20\n1,5,30\n2,5,40\n",
            "in.csv",
        )
        .unwrap();
        assert_eq!(t.names, ["u", "v"]);
        let mut o = [0.0; 2];
        for (time, want) in [
            (-1.0, [1.0, 10.0]),
            (0.0, [1.0, 10.0]),
            (0.5, [2.0, 15.0]),
            // At an event: the value after it.
            (1.0, [5.0, 30.0]),
            (1.5, [5.0, 35.0]),
            (9.0, [5.0, 40.0]),
        ] {
            t.values_at(time, &mut o);
            assert_eq!(o, want, "t = {time}");
        }
    }

    #[test]
    fn bad_tables_name_the_line() {
        for (text, needle) in [
            ("time,u\n0,1\n1,x\n", "line 3: 'x' is not a number"),
            ("time,u\n1,1\n0,1\n", "line 3: time 0 is before"),
            ("time,u\n0,1,2\n", "line 2: 3 fields, the header has 2"),
            ("time\n0\n", "line 1: no input column"),
            ("time,u\n", "has no data rows"),
        ] {
            let e = InputTable::parse_csv(text, "in.csv")
                .unwrap_err()
                .to_string();
            assert!(e.contains("input file in.csv") && e.contains(needle), "{e}");
        }
    }
}
