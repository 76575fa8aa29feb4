//! `pulsescope run --show-parameters`: every nominal value of a network preset that a case
//! input can refer to, with its `parameter` name and target as case files write them
//! ([`crate::study::case::nominal`]).

use super::output::write_aligned;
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
            let header: Vec<String> = ["parameter", "target", "nominal", "unit", "what"]
                .iter()
                .map(|s| s.to_string())
                .collect();
            let body: Vec<Vec<String>> = rows
                .iter()
                .map(|r| {
                    vec![
                        r.parameter.clone(),
                        r.target.clone(),
                        shown(r.value),
                        r.unit.clone(),
                        r.note.clone(),
                    ]
                })
                .collect();
            let mut s = format!(
                "Nominal values of `{}` that case inputs refer to (a *_factor multiplies the \
                 value of its target; absolute inputs replace it)\n",
                sc.name
            );
            write_aligned(&mut s, &header, &body);
            w.write_all(s.as_bytes()).map_err(|e| e.to_string())
        }
    };
    res.map_err(|e| CliError::failed(format!("writing the parameters: {e}")))
}
