//! `pulsescope design` and `pulsescope analyze`: the UQ engine for any external model.
//!
//! ```text
//! pulsescope design --dim 3 --level 5 --bounds=-3.14:3.14,-3.14:3.14,-3.14:3.14 > design.csv
//! (run the model at each row's x1..xD, write values.csv: a header of output names, one row per
//!  design point in the design's order)
//! pulsescope analyze --design design.csv --values values.csv --order 3
//! ```

use super::output::write_aligned;
use super::{CliError, Format};
use crate::uq::pce::Projector;
use crate::uq::sobol::{first_label, second_label, total_label};
use crate::uq::{Basis, Distribution, OutputStatistics, Rule, SparseGrid, UqError};
use clap::{Args, ValueEnum};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Quadrature rule of a design.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RuleArg {
    /// Smolyak sparse grid on nested Gauss-Patterson rules (level 1 = one point).
    GaussPatterson,
    /// Full tensor Gauss-Legendre grid with LEVEL points per dimension.
    GaussLegendre,
}

impl From<RuleArg> for Rule {
    fn from(r: RuleArg) -> Rule {
        match r {
            RuleArg::GaussPatterson => Rule::GaussPatterson,
            RuleArg::GaussLegendre => Rule::GaussLegendre,
        }
    }
}

/// Points and weights of a sparse-grid (or tensor) design, one row per point.
///
/// CSV columns: `k,level,key,xi1..xiD[,x1..xD],weight`:
/// - `k`: 0-based row index; rows are ordered level by level, so the design of level L-1 is
///   the first rows of the design of level L (Gauss-Patterson);
/// - `level`: the level at which the point first appears;
/// - `key`: stable identity of the point, per dimension the index of its node in the
///   127-point Gauss-Patterson rule, joined by `-` (e.g. `63-31-63`);
/// - `xi1..xiD`: coordinates on [-1, 1]^D (what `analyze` reads);
/// - `x1..xD`: physical coordinates (only with `--bounds`), `x = (a+b)/2 + (b-a)/2 xi`;
/// - `weight`: quadrature weight for the uniform probability measure (sum 1, may be < 0).
///
/// Numbers are printed in the shortest form that reads back to the same f64.
#[derive(Args, Debug)]
pub struct DesignArgs {
    /// Number of uncertain inputs.
    #[arg(long, value_parser = super::whole_arg)]
    pub dim: usize,
    /// Gauss-Patterson: Smolyak level 1..=7 (d=3 l=5: 351 points). Gauss-Legendre: points per
    /// dimension.
    #[arg(long, value_parser = super::whole_arg)]
    pub level: usize,
    /// 1D rule family.
    #[arg(long, value_enum, default_value = "gauss-patterson")]
    pub rule: RuleArg,
    /// Uniform input bounds `a1:b1,a2:b2,...` (one pair per dimension) to add physical
    /// coordinates.
    #[arg(long, allow_hyphen_values = true)]
    pub bounds: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
}

/// Polynomial-chaos analysis of model outputs on a design.
///
/// Reads a design written by `design` (its `xi*` and `weight` columns) and a CSV of outputs
/// (header of names, one row per design point, in the design's order, one column per output),
/// projects every output on the orthonormal Legendre basis of total degree ORDER and prints per
/// output: mean, std, first-order, second-order and total Sobol' indices, and the correlation
/// with each input. The order must be resolved by the design: the discrete Gram matrix of the
/// basis must be the identity to 1e-10, otherwise the error says which Gauss-Patterson level is
/// needed.
///
/// CSV output: one row per output, columns `output,mean,std,S_x1..,S_xi_xj..,ST_x1..,rho_x1..`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// Design CSV (from `pulsescope design`).
    #[arg(long)]
    pub design: PathBuf,
    /// Output values CSV: header of output names, one row per design point.
    #[arg(long)]
    pub values: PathBuf,
    /// Total order of the polynomial chaos.
    #[arg(long, default_value_t = 3, value_parser = super::whole_arg)]
    pub order: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// Errors of the design and analyze commands, each naming file, row, column and value.
#[derive(Debug, thiserror::Error)]
pub enum UqCmdError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: malformed CSV near line {line}: {message}")]
    Csv {
        path: PathBuf,
        line: u64,
        message: String,
    },
    #[error("{path}: empty file; expected a header line and one row per design point")]
    Empty { path: PathBuf },
    #[error(
        "{path}: no column `{column}`; expected the header of `pulsescope design` ({expected})"
    )]
    MissingColumn {
        path: PathBuf,
        column: String,
        expected: &'static str,
    },
    #[error(
        "{path}: line {line}, column `{column}`: missing value; every cell must hold a number"
    )]
    MissingCell {
        path: PathBuf,
        line: u64,
        column: String,
    },
    #[error("{path}: line {line}, column `{column}`: `{value}` is not a finite number")]
    NotNumeric {
        path: PathBuf,
        line: u64,
        column: String,
        value: String,
    },
    #[error("{path}: line {line} has {found} fields but the header has {expected}")]
    FieldCount {
        path: PathBuf,
        line: u64,
        found: usize,
        expected: usize,
    },
    #[error(
        "{values} has {rows} data rows but the design {design} has {points} points; the values \
         file needs one row per design point, in the design's order"
    )]
    RowCount {
        values: PathBuf,
        rows: usize,
        design: PathBuf,
        points: usize,
    },
    #[error("{path}: line {line}, column `{column}`: {value} is outside [-1, 1]; the xi columns are reference coordinates")]
    OutOfRange {
        path: PathBuf,
        line: u64,
        column: String,
        value: f64,
    },
    #[error(
        "{path}: the weights sum to {sum}, expected 1 (weights of the uniform probability measure)"
    )]
    WeightSum { path: PathBuf, sum: f64 },
    #[error("--bounds `{value}`: {reason}")]
    Bounds { value: String, reason: String },
    #[error("{path}: {source}")]
    Design { path: PathBuf, source: UqError },
    #[error(transparent)]
    Uq(#[from] UqError),
}

impl From<UqCmdError> for CliError {
    fn from(e: UqCmdError) -> Self {
        CliError::input(e.to_string())
    }
}

/// Runs `pulsescope design`.
pub fn design(args: &DesignArgs) -> Result<(), CliError> {
    let grid = SparseGrid::new(args.dim, args.level, args.rule.into()).map_err(UqCmdError::from)?;
    let inputs = match &args.bounds {
        Some(b) => Some(parse_bounds(b, args.dim)?),
        None => None,
    };
    let text = render_design(&grid, inputs.as_deref(), args.format)?;
    write_stdout(&text)
}

/// Runs `pulsescope analyze`.
pub fn analyze(args: &AnalyzeArgs) -> Result<(), CliError> {
    let design = read_design(&args.design)?;
    let values = read_values(&args.values)?;
    if values.rows != design.weights.len() {
        return Err(UqCmdError::RowCount {
            values: args.values.clone(),
            rows: values.rows,
            design: args.design.clone(),
            points: design.weights.len(),
        }
        .into());
    }
    let basis = Basis::total_degree(design.dim, args.order).map_err(UqCmdError::from)?;
    let projector =
        Projector::new(basis, &design.points, &design.weights).map_err(|e| UqCmdError::Design {
            path: args.design.clone(),
            source: e,
        })?;
    projector
        .ensure_resolved()
        .map_err(|e| UqCmdError::Design {
            path: args.design.clone(),
            source: e,
        })?;
    let pce = projector
        .project(faer::MatRef::from_row_major_slice(
            &values.data,
            values.rows,
            values.names.len(),
        ))
        .map_err(|e| CliError::failed(e.to_string()))?;
    let stats = pce.statistics();
    let info = AnalysisInfo {
        order: args.order,
        terms: projector.basis().len(),
        points: design.weights.len(),
        gram_deviation: projector.gram_deviation(),
        inputs: (1..=design.dim).map(|j| format!("x{j}")).collect(),
    };
    let text = render_analysis(&info, &values.names, &stats, args.format)?;
    write_stdout(&text)
}

fn write_stdout(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| CliError::failed(format!("cannot write the output: {e}")))
}

fn parse_bounds(s: &str, dim: usize) -> Result<Vec<Distribution>, UqCmdError> {
    let err = |reason: String| UqCmdError::Bounds {
        value: s.to_string(),
        reason,
    };
    let pairs: Vec<&str> = s.split(',').collect();
    if pairs.len() != dim {
        return Err(err(format!(
            "{} pair(s) given, --dim is {dim}; expected one a:b pair per dimension",
            pairs.len()
        )));
    }
    pairs
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let (a, b) = p.split_once(':').ok_or_else(|| {
                err(format!(
                    "pair {} `{p}` is not of the form a:b (e.g. -3.14:3.14)",
                    j + 1
                ))
            })?;
            let num = |t: &str| {
                t.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| err(format!("pair {}: `{t}` is not a finite number", j + 1)))
            };
            let (a, b) = (num(a)?, num(b)?);
            Distribution::uniform(a, b)
                .map_err(|_| err(format!("pair {}: need a < b, got {a}:{b}", j + 1)))
        })
        .collect()
}

fn render_design(
    grid: &SparseGrid,
    inputs: Option<&[Distribution]>,
    format: Format,
) -> Result<String, UqCmdError> {
    let d = grid.dim();
    let phys = match inputs {
        Some(i) => Some(grid.physical_points(i)?),
        None => None,
    };
    let mut header: Vec<String> = vec!["k".into(), "level".into(), "key".into()];
    header.extend((1..=d).map(|j| format!("xi{j}")));
    if phys.is_some() {
        header.extend((1..=d).map(|j| format!("x{j}")));
    }
    header.push("weight".into());
    let row = |k: usize| -> Vec<String> {
        let mut r = vec![
            k.to_string(),
            grid.first_levels()[k].to_string(),
            grid.keys()[k].to_string(),
        ];
        r.extend(grid.point(k).iter().map(|v| v.to_string()));
        if let Some(p) = &phys {
            r.extend(p[k * d..(k + 1) * d].iter().map(|v| v.to_string()));
        }
        r.push(grid.weights()[k].to_string());
        r
    };
    let mut s = String::new();
    match format {
        Format::Csv => {
            s.push_str(&header.join(","));
            s.push('\n');
            for k in 0..grid.len() {
                s.push_str(&row(k).join(","));
                s.push('\n');
            }
        }
        Format::Table => {
            let rows: Vec<Vec<String>> = (0..grid.len()).map(row).collect();
            let _ = writeln!(
                s,
                "# {} design, dim {}, level {}: {} points",
                grid.rule().name(),
                d,
                grid.level(),
                grid.len()
            );
            write_aligned(&mut s, &header, &rows);
        }
        Format::Json => {
            let points: Vec<serde_json::Value> = (0..grid.len())
                .map(|k| {
                    let mut o = serde_json::json!({
                        "k": k,
                        "level": grid.first_levels()[k],
                        "key": grid.keys()[k].to_string(),
                        "xi": grid.point(k),
                        "weight": grid.weights()[k],
                    });
                    if let Some(p) = &phys {
                        o["x"] = serde_json::json!(&p[k * d..(k + 1) * d]);
                    }
                    o
                })
                .collect();
            let bounds = inputs.map(|i| i.iter().map(|d| d.support()).collect::<Vec<_>>());
            let v = serde_json::json!({
                "rule": grid.rule().name(),
                "dim": d,
                "level": grid.level(),
                "n_points": grid.len(),
                "bounds": bounds,
                "points": points,
            });
            s = serde_json::to_string_pretty(&v).unwrap_or_default();
            s.push('\n');
        }
    }
    Ok(s)
}

/// A design read back: reference points (row-major) and weights.
struct DesignFile {
    dim: usize,
    points: Vec<f64>,
    weights: Vec<f64>,
}

/// A CSV read as text: header, cells (row-major) and the line number of each row.
struct Table {
    names: Vec<String>,
    cells: Vec<String>,
    lines: Vec<u64>,
}

impl Table {
    fn rows(&self) -> usize {
        self.lines.len()
    }

    /// Column `j` parsed as finite numbers; names the first bad cell.
    fn numeric_column(&self, path: &Path, j: usize) -> Result<Vec<f64>, UqCmdError> {
        let w = self.names.len();
        (0..self.rows())
            .map(|r| {
                let cell = &self.cells[r * w + j];
                cell.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| UqCmdError::NotNumeric {
                        path: path.to_path_buf(),
                        line: self.lines[r],
                        column: self.names[j].clone(),
                        value: cell.clone(),
                    })
            })
            .collect()
    }
}

fn read_csv(path: &Path) -> Result<Table, UqCmdError> {
    let text = std::fs::read_to_string(path).map_err(|e| UqCmdError::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let csv_err = |e: csv::Error| UqCmdError::Csv {
        path: path.to_path_buf(),
        line: e.position().map_or(0, |p| p.line()),
        message: e.to_string(),
    };
    let names: Vec<String> = rdr
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(str::to_string)
        .collect();
    if names.is_empty() || names.iter().all(|n| n.is_empty()) {
        return Err(UqCmdError::Empty {
            path: path.to_path_buf(),
        });
    }
    let mut cells = Vec::new();
    let mut lines = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(csv_err)?;
        let line = rec.position().map_or(0, |p| p.line());
        if rec.len() == 1 && rec.get(0) == Some("") && names.len() > 1 {
            continue; // blank line
        }
        if rec.len() > names.len() {
            return Err(UqCmdError::FieldCount {
                path: path.to_path_buf(),
                line,
                found: rec.len(),
                expected: names.len(),
            });
        }
        for (j, name) in names.iter().enumerate() {
            let cell = rec.get(j).unwrap_or("");
            if cell.is_empty() {
                return Err(UqCmdError::MissingCell {
                    path: path.to_path_buf(),
                    line,
                    column: name.clone(),
                });
            }
            cells.push(cell.to_string());
        }
        lines.push(line);
    }
    Ok(Table {
        names,
        cells,
        lines,
    })
}

fn read_design(path: &Path) -> Result<DesignFile, UqCmdError> {
    const EXPECTED: &str = "k,level,key,xi1..xiD[,x1..xD],weight";
    let t = read_csv(path)?;
    let col = |name: &str| t.names.iter().position(|n| n == name);
    let xi_cols: Vec<usize> = (1..).map_while(|j| col(&format!("xi{j}"))).collect();
    if xi_cols.is_empty() {
        return Err(UqCmdError::MissingColumn {
            path: path.to_path_buf(),
            column: "xi1".into(),
            expected: EXPECTED,
        });
    }
    let wcol = col("weight").ok_or_else(|| UqCmdError::MissingColumn {
        path: path.to_path_buf(),
        column: "weight".into(),
        expected: EXPECTED,
    })?;
    let dim = xi_cols.len();
    let coords: Vec<Vec<f64>> = xi_cols
        .iter()
        .map(|&j| t.numeric_column(path, j))
        .collect::<Result<_, _>>()?;
    let weights = t.numeric_column(path, wcol)?;
    let mut points = Vec::with_capacity(t.rows() * dim);
    for r in 0..t.rows() {
        for (c, &j) in coords.iter().zip(&xi_cols) {
            let v = c[r];
            if v.abs() > 1.0 {
                return Err(UqCmdError::OutOfRange {
                    path: path.to_path_buf(),
                    line: t.lines[r],
                    column: t.names[j].clone(),
                    value: v,
                });
            }
            points.push(v);
        }
    }
    if weights.is_empty() {
        return Err(UqCmdError::Empty {
            path: path.to_path_buf(),
        });
    }
    let sum: f64 = weights.iter().sum();
    if (sum - 1.0).abs() > 1e-8 {
        return Err(UqCmdError::WeightSum {
            path: path.to_path_buf(),
            sum,
        });
    }
    Ok(DesignFile {
        dim,
        points,
        weights,
    })
}

/// Output values: names and a row-major `rows x names.len()` matrix.
struct Values {
    names: Vec<String>,
    data: Vec<f64>,
    rows: usize,
}

fn read_values(path: &Path) -> Result<Values, UqCmdError> {
    let t = read_csv(path)?;
    if t.rows() == 0 {
        return Err(UqCmdError::Empty {
            path: path.to_path_buf(),
        });
    }
    let cols: Vec<Vec<f64>> = (0..t.names.len())
        .map(|j| t.numeric_column(path, j))
        .collect::<Result<_, _>>()?;
    let w = t.names.len();
    let mut data = vec![0.0; t.rows() * w];
    for (j, c) in cols.iter().enumerate() {
        for (r, &v) in c.iter().enumerate() {
            data[r * w + j] = v;
        }
    }
    Ok(Values {
        rows: t.rows(),
        names: t.names,
        data,
    })
}

struct AnalysisInfo {
    order: usize,
    terms: usize,
    points: usize,
    gram_deviation: f64,
    inputs: Vec<String>,
}

fn render_analysis(
    info: &AnalysisInfo,
    names: &[String],
    stats: &[OutputStatistics],
    format: Format,
) -> Result<String, UqCmdError> {
    let d = info.inputs.len();
    let pairs: Vec<(usize, usize)> = (0..d)
        .flat_map(|i| (i + 1..d).map(move |j| (i, j)))
        .collect();
    let mut s = String::new();
    match format {
        Format::Csv => s = analysis_csv(info, names, stats, &pairs),
        Format::Json => {
            let outputs: Vec<serde_json::Value> = names
                .iter()
                .zip(stats)
                .map(|(n, st)| {
                    serde_json::json!({
                        "name": n,
                        "mean": st.mean,
                        "std": st.std,
                        "variance": st.variance,
                        "first": st.first,
                        "second": st.second,
                        "total": st.total,
                        "correlation": st.correlation,
                    })
                })
                .collect();
            let v = serde_json::json!({
                "order": info.order,
                "terms": info.terms,
                "points": info.points,
                "gram_deviation": info.gram_deviation,
                "inputs": info.inputs,
                "outputs": outputs,
            });
            s = serde_json::to_string_pretty(&v).unwrap_or_default();
            s.push('\n');
        }
        Format::Table => {
            let _ = writeln!(
                s,
                "# polynomial chaos of total order {}: {} terms on {} points (Gram deviation {:.1e})",
                info.order, info.terms, info.points, info.gram_deviation
            );
            for (name, st) in names.iter().zip(stats) {
                let _ = writeln!(s, "\n{name}: mean {:.6e}  std {:.6e}", st.mean, st.std);
                let header: Vec<String> = ["input", "S_i", "S_Ti", "rho"]
                    .iter()
                    .map(|x| x.to_string())
                    .collect();
                let rows: Vec<Vec<String>> = (0..d)
                    .map(|i| {
                        vec![
                            info.inputs[i].clone(),
                            format!("{:.4}", st.first[i]),
                            format!("{:.4}", st.total[i]),
                            format!("{:+.4}", st.correlation[i]),
                        ]
                    })
                    .collect();
                write_aligned(&mut s, &header, &rows);
                if !pairs.is_empty() {
                    let parts: Vec<String> = pairs
                        .iter()
                        .map(|&(i, j)| {
                            format!(
                                "{}-{} {:.4}",
                                info.inputs[i], info.inputs[j], st.second[i][j]
                            )
                        })
                        .collect();
                    let _ = writeln!(s, "  S_ij: {}", parts.join("  "));
                }
            }
        }
    }
    Ok(s)
}

/// The analysis as CSV: one row per output (mean, std, Sobol' indices, correlations).
fn analysis_csv(
    info: &AnalysisInfo,
    names: &[String],
    stats: &[OutputStatistics],
    pairs: &[(usize, usize)],
) -> String {
    let mut s = String::new();
    let mut h: Vec<String> = vec!["output".into(), "mean".into(), "std".into()];
    h.extend(info.inputs.iter().map(|x| first_label(x)));
    h.extend(
        pairs
            .iter()
            .map(|&(i, j)| second_label(&info.inputs[i], &info.inputs[j])),
    );
    h.extend(info.inputs.iter().map(|x| total_label(x)));
    h.extend(info.inputs.iter().map(|x| format!("rho_{x}")));
    s.push_str(&h.join(","));
    s.push('\n');
    for (name, st) in names.iter().zip(stats) {
        let mut r: Vec<String> = vec![csv_quote(name), st.mean.to_string(), st.std.to_string()];
        r.extend(st.first.iter().map(|v| v.to_string()));
        r.extend(pairs.iter().map(|&(i, j)| st.second[i][j].to_string()));
        r.extend(st.total.iter().map(|v| v.to_string()));
        r.extend(st.correlation.iter().map(|v| v.to_string()));
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

fn csv_quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
