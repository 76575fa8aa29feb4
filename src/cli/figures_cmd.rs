//! `pulsescope figures`: the paper's figures from a study directory (argument conversion only;
//! the drawing is [`crate::figures`]).
//!
//! ```text
//! pulsescope figures studies/inflow [--out FIGDIR] [--format svg|png] [--qoi pp|ad|rm|...]
//!                    [--arteries 1,18,37,41] [--compare studies/proximal,studies/proximal-distal]
//!                    [--size 1200x800] [--dpi 300]
//! ```

use super::CliError;
use crate::figures::{self, FigureOptions, FiguresError, ImageFormat};
use crate::study::Qoi;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::time::Instant;

/// Image format of the figure files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum FormatArg {
    #[default]
    Svg,
    Png,
}

/// Write the paper's figure set of a study directory (finished or not: the last complete
/// level), each figure a file, with an index FIGDIR/README.md of one-line captions.
///
/// Figures: mean ± std along the main paths from the root against generation × distance, with
/// the nominal run in grey (the quantity and AF); first-order and total Sobol' indices of every
/// artery by group; group pies; E[q | input] with the runs projected for the chosen arteries;
/// the correlation with each input along aorta → right leg; group means ± std of PP, AD and RM
/// (side by side with the --compare studies); the network schematic coloured by mean, std,
/// each input's first-order index and the dominant input; the Sobol' indices against level at
/// the four arteries whose indices change most into the last level (with the hold-out error
/// and the convergence verdict).
#[derive(Args, Debug)]
pub struct FiguresArgs {
    /// Study directory.
    pub dir: PathBuf,
    /// Output directory [default: DIR/figures].
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "svg")]
    pub format: FormatArg,
    /// Quantity of the path, Sobol', E[q | input], correlation and network figures (one the
    /// study keeps).
    #[arg(long, value_parser = super::qoi_parser(), default_value = "pp")]
    pub qoi: Qoi,
    /// Artery ids of the E[q | input] panels (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1,18,37,41")]
    pub arteries: Vec<u32>,
    /// Other study directories for the side-by-side group figure (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub compare: Vec<PathBuf>,
    /// Every figure WIDTHxHEIGHT pixels, each from 100 to 10000 (text and marks scale with
    /// it) [default: each figure's own size, e.g. 1100x750 for the path figures].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// The pixel density the PNG files record, 30 to 2400 dots per inch (a figure W pixels
    /// wide prints W/DPI inches wide; PNG only).
    #[arg(long, value_name = "DPI")]
    pub dpi: Option<u32>,
}

/// `WxH` as two whole numbers (the range is checked with the figures' other options).
fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("expected WIDTHxHEIGHT in pixels, e.g. 1200x800 (got {s:?})");
    let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let n = |v: &str| v.trim().parse::<u32>().map_err(|_| bad());
    Ok((n(w)?, n(h)?))
}

/// An unknown `--arteries` id, named with the network's ids as ranges (`1..55`), checked
/// before any figure is drawn. A directory that does not open as a study is left to
/// [`figures::write_figures`], which says why.
fn check_arteries(a: &FiguresArgs) -> Result<(), CliError> {
    let Ok(opened) = crate::study::store::open(&a.dir) else {
        return Ok(());
    };
    let net = &opened.study.case.scenario.network;
    match a.arteries.iter().find(|&&id| net.index_of(id).is_none()) {
        None => Ok(()),
        Some(id) => Err(CliError::input(format!(
            "--arteries = {id}: network `{}` has no artery {id}; allowed: artery ids {}",
            net.name,
            id_ranges(net.vessels.iter().map(|v| v.id))
        ))),
    }
}

/// Whole numbers as runs of consecutive values: `1..55`, or `1..3, 7, 9..12`.
pub fn id_ranges(ids: impl IntoIterator<Item = u32>) -> String {
    let mut v: Vec<u32> = ids.into_iter().collect();
    v.sort_unstable();
    v.dedup();
    let mut runs: Vec<(u32, u32)> = Vec::new();
    for id in v {
        match runs.last_mut() {
            Some((_, hi)) if *hi + 1 == id => *hi = id,
            _ => runs.push((id, id)),
        }
    }
    runs.iter()
        .map(|&(lo, hi)| {
            if lo == hi {
                lo.to_string()
            } else {
                format!("{lo}..{hi}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn figures(a: &FiguresArgs) -> Result<(), CliError> {
    check_arteries(a)?;
    let opts = FigureOptions {
        out: a.out.clone(),
        format: match a.format {
            FormatArg::Svg => ImageFormat::Svg,
            FormatArg::Png => ImageFormat::Png,
        },
        qoi: a.qoi,
        arteries: a.arteries.clone(),
        compare: a.compare.clone(),
        size: a.size,
        dpi: a.dpi,
    };
    let t0 = Instant::now();
    let w = figures::write_figures(&a.dir, &opts).map_err(|e| match e {
        FiguresError::Study { .. } | FiguresError::Argument { .. } => {
            CliError::input(e.to_string())
        }
        _ => CliError::failed(e.to_string()),
    })?;
    for (dir, rejected, conflicts) in &w.unused_records {
        if let Some(m) = super::status::unused_warning(dir, *rejected, *conflicts) {
            eprintln!("{m}");
        }
    }
    eprintln!(
        "{} figures in {} ({:.2} s); index: {}",
        w.figures.len(),
        w.dir.display(),
        t0.elapsed().as_secs_f64(),
        w.index.display()
    );
    Ok(())
}
