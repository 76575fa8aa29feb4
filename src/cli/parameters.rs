//! `pulsescope run --show-parameters`: every nominal value of a network preset that a case
//! input can refer to, with its `parameter` name and target as case files write them
//! ([`crate::study::case::nominal`]).

use super::{CliError, Format};
use crate::preset::Scenario;
use crate::study::case::nominal::nominal_rows;
use std::io::Write;

/// Six significant digits, in scientific notation outside [1e-3, 1e6).
fn shown(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{}", (x * 1e6).round() / 1e6)
    } else {
        format!("{x:.5e}")
    }
}

/// Prints the rows as a table, JSON or CSV on stdout.
pub fn show(sc: &Scenario, format: Format) -> Result<(), CliError> {
    let rows = nominal_rows(sc);
    let out = std::io::stdout();
    let mut w = out.lock();
    let res = match format {
        Format::Json => serde_json::to_writer_pretty(&mut w, &rows)
            .map_err(|e| e.to_string())
            .and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => {
            let mut c = csv::Writer::from_writer(&mut w);
            rows.iter()
                .try_for_each(|r| c.serialize(r))
                .and_then(|_| c.flush().map_err(csv::Error::from))
                .map_err(|e| e.to_string())
        }
        Format::Table => {
            let cells: Vec<[String; 5]> = rows
                .iter()
                .map(|r| {
                    [
                        r.parameter.clone(),
                        r.target.clone(),
                        shown(r.value),
                        r.unit.clone(),
                        r.note.clone(),
                    ]
                })
                .collect();
            let header = ["parameter", "target", "nominal", "unit", "what"].map(String::from);
            let mut width = [0usize; 5];
            for c in cells.iter().chain(std::iter::once(&header)) {
                for (w, x) in width.iter_mut().zip(c) {
                    *w = (*w).max(x.chars().count());
                }
            }
            let mut s = format!(
                "Nominal values of `{}` that case inputs refer to (a *_factor multiplies the \
                 value of its target; absolute inputs replace it)\n",
                sc.name
            );
            for c in std::iter::once(&header).chain(&cells) {
                // Names left, numbers right.
                let line = format!(
                    "{:<w0$}  {:<w1$}  {:>w2$}  {:<w3$}  {}",
                    c[0],
                    c[1],
                    c[2],
                    c[3],
                    c[4],
                    w0 = width[0],
                    w1 = width[1],
                    w2 = width[2],
                    w3 = width[3]
                );
                s.push_str(line.trim_end());
                s.push('\n');
            }
            w.write_all(s.as_bytes()).map_err(|e| e.to_string())
        }
    };
    res.map_err(|e| CliError::failed(format!("writing the parameters: {e}")))
}
