//! The paper's figures from a study store (`pulsescope figures DIR`): one file per figure
//! (SVG or PNG, drawn with plotters, no system libraries) and an index `README.md` with a
//! one-line caption each.
//!
//! ```text
//! data      the store -> statistics of the last complete level (as `report`), its chaos,
//!           the samples of the level, the nominal run (centre point xi = 0)
//! paths     mean ± std along the main paths from the root, AF, correlations along a path
//! sobol     first-order and total indices of every artery by group; group pies
//! conditional  E[q | input] with the samples projected, for chosen arteries
//! groups    group means ± std of PP, AD, RM, side by side for several studies
//! network   the schematic (preset::layout_of) coloured by a per-artery statistic
//! convergence  Sobol' indices against level at the arteries whose indices move most
//! style     palette (Okabe-Ito, viridis), embedded font, backends
//! ```
//!
//! Statistics are never recomputed differently: means, std, Sobol' indices and correlations
//! are [`crate::study::LevelStatistics`]' (Sudret 2008 from the chaos coefficients), and
//! `E[q | input]` is [`crate::uq::Pce::conditional_mean`] of the same level's chaos.

mod conditional;
mod convergence;
mod data;
mod groups;
mod network;
mod paths;
mod sobol;
mod style;

pub use data::StudyData;
pub use style::{ImageFormat, OKABE_ITO};

use crate::study::Qoi;
use std::path::{Path, PathBuf};

/// Why figures could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FiguresError {
    #[error("{dir}: {message}")]
    Study { dir: String, message: String },
    #[error("{field} = {value} is not allowed: {allowed}")]
    Argument {
        field: String,
        value: String,
        allowed: String,
    },
    #[error("cannot write {path}: {message}")]
    Write { path: String, message: String },
    #[error("drawing failed: {0}")]
    Draw(String),
}

/// What to draw and where.
#[derive(Clone, Debug)]
pub struct FigureOptions {
    /// Output directory (default: `DIR/figures`).
    pub out: Option<PathBuf>,
    pub format: ImageFormat,
    /// The quantity of the path, Sobol', conditional, correlation and network figures.
    pub qoi: Qoi,
    /// Artery ids of the `E[q | input]` panels.
    pub arteries: Vec<u32>,
    /// Other studies for the side-by-side group figure.
    pub compare: Vec<PathBuf>,
    /// Width and height of every figure [px] (default: each figure's own size).
    pub size: Option<(u32, u32)>,
    /// The pixel density a PNG records [dpi] (PNG only).
    pub dpi: Option<u32>,
}

impl Default for FigureOptions {
    fn default() -> Self {
        FigureOptions {
            out: None,
            format: ImageFormat::Svg,
            qoi: Qoi::Pp,
            arteries: DEFAULT_ARTERIES.to_vec(),
            compare: Vec::new(),
            size: None,
            dpi: None,
        }
    }
}

/// The paper's E[PP | T] arteries: ascending aorta, thoracic aorta I, abdominal III and V.
pub const DEFAULT_ARTERIES: [u32; 4] = [1, 18, 37, 41];

/// One written figure.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureFile {
    /// File name inside the output directory.
    pub file: String,
    /// Its title (as drawn).
    pub title: String,
    /// The one-line caption of the index.
    pub caption: String,
}

/// What [`write_figures`] wrote.
#[derive(Clone, Debug)]
pub struct Written {
    pub dir: PathBuf,
    /// Per study read (this one, then the compared ones) with records not used: its
    /// directory, the rejected records and the keys with differing records.
    pub unused_records: Vec<(PathBuf, usize, usize)>,
    pub figures: Vec<FigureFile>,
    pub index: PathBuf,
}

/// Writes the figure set of the study in `dir` (and the index `README.md`).
pub fn write_figures(dir: &Path, opts: &FigureOptions) -> Result<Written, FiguresError> {
    let output = check_output(opts)?;
    let data = StudyData::load(dir)?;
    let q = data
        .qoi_index(opts.qoi)
        .ok_or_else(|| FiguresError::Argument {
            field: "--qoi".into(),
            value: opts.qoi.name().into(),
            allowed: format!("a quantity the study keeps: {}", data.kept()),
        })?;
    let vessels = artery_vessels(&data, &opts.arteries)?;
    let others = opts
        .compare
        .iter()
        .map(|d| StudyData::load(d))
        .collect::<Result<Vec<_>, _>>()?;
    let out = opts.out.clone().unwrap_or_else(|| dir.join("figures"));
    std::fs::create_dir_all(&out).map_err(|e| FiguresError::Write {
        path: out.display().to_string(),
        message: e.to_string(),
    })?;
    let sink = Sink {
        dir: &out,
        format: opts.format,
        output,
    };
    let mut figures = Vec::new();
    figures.extend(paths::write(&sink, &data, q)?);
    figures.extend(sobol::write(&sink, &data, q)?);
    figures.extend(conditional::write(&sink, &data, q, &vessels)?);
    figures.extend(paths::write_correlation(&sink, &data, q)?);
    let mut all: Vec<&StudyData> = vec![&data];
    all.extend(others.iter());
    figures.extend(groups::write(&sink, &all)?);
    figures.extend(network::write(&sink, &data, q)?);
    figures.extend(convergence::write(&sink, &data, q, &vessels)?);
    let index = out.join("README.md");
    std::fs::write(&index, index_text(&data, &figures)).map_err(|e| FiguresError::Write {
        path: index.display().to_string(),
        message: e.to_string(),
    })?;
    let unused_records = all
        .iter()
        .filter(|d| d.unused_records != (0, 0))
        .map(|d| (d.dir.clone(), d.unused_records.0, d.unused_records.1))
        .collect();
    Ok(Written {
        dir: out,
        unused_records,
        figures,
        index,
    })
}

/// Where figures go, in which format and size.
pub(crate) struct Sink<'a> {
    pub dir: &'a Path,
    pub format: ImageFormat,
    pub output: style::Output,
}

impl Sink<'_> {
    /// Renders `fig` as `<stem>.<ext>` and returns its index entry.
    pub fn put<F: style::Figure>(
        &self,
        stem: &str,
        fig: &F,
        title: String,
        caption: String,
    ) -> Result<FigureFile, FiguresError> {
        let file = format!("{stem}.{}", self.format.extension());
        style::render(fig, &self.dir.join(&file), self.format, self.output)?;
        Ok(FigureFile {
            file,
            title,
            caption,
        })
    }
}

/// `size` and `dpi` checked against [`style::SIZE_RANGE`] and [`style::DPI_RANGE`]; a dpi
/// only for PNG.
fn check_output(opts: &FigureOptions) -> Result<style::Output, FiguresError> {
    if let Some((w, h)) = opts.size {
        if !style::SIZE_RANGE.contains(&w) || !style::SIZE_RANGE.contains(&h) {
            return Err(FiguresError::Argument {
                field: "--size".into(),
                value: format!("{w}x{h}"),
                allowed: format!(
                    "WIDTHxHEIGHT in pixels, each from {} to {} (e.g. 1200x800)",
                    style::SIZE_RANGE.start(),
                    style::SIZE_RANGE.end()
                ),
            });
        }
    }
    if let Some(d) = opts.dpi {
        if opts.format != ImageFormat::Png {
            return Err(FiguresError::Argument {
                field: "--dpi".into(),
                value: d.to_string(),
                allowed: "with --format png only (an SVG's size is --size)".into(),
            });
        }
        if !style::DPI_RANGE.contains(&d) {
            return Err(FiguresError::Argument {
                field: "--dpi".into(),
                value: d.to_string(),
                allowed: format!(
                    "dots per inch from {} to {}",
                    style::DPI_RANGE.start(),
                    style::DPI_RANGE.end()
                ),
            });
        }
    }
    Ok(style::Output {
        size: opts.size,
        dpi: opts.dpi,
    })
}

/// Vessel indices of artery ids; an unknown id is an error naming the valid ones.
fn artery_vessels(data: &StudyData, ids: &[u32]) -> Result<Vec<usize>, FiguresError> {
    if ids.is_empty() {
        return Err(FiguresError::Argument {
            field: "--arteries".into(),
            value: String::new(),
            allowed: "at least one artery id".into(),
        });
    }
    ids.iter()
        .map(|&id| {
            data.network.index_of(id).ok_or_else(|| {
                let known: Vec<String> = data
                    .network
                    .vessels
                    .iter()
                    .map(|v| v.id.to_string())
                    .collect();
                FiguresError::Argument {
                    field: "--arteries".into(),
                    value: id.to_string(),
                    allowed: format!(
                        "artery ids of network `{}`: {}",
                        data.network.name,
                        known.join(", ")
                    ),
                }
            })
        })
        .collect()
}

/// Markdown index: each figure embedded with its caption.
fn index_text(data: &StudyData, figures: &[FigureFile]) -> String {
    let mut s = format!(
        "# Figures of study `{}`\n\n{}. Written by `pulsescope figures {}`. Statistics of the \
         last complete level (as `pulsescope report`): mean, std, Sobol' indices and \
         correlations from the polynomial chaos of that level (Sudret 2008); the nominal run is \
         the centre point of the grid (every input at its mean). Pressures in mmHg, AD in %. Colours: \
         Okabe-Ito (series), viridis (maps).\n\n",
        data.case,
        data.title_tail(),
        data.dir.display()
    );
    for f in figures {
        s.push_str(&format!(
            "## {}\n\n![{}]({})\n\n{}\n\n",
            f.title, f.title, f.file, f.caption
        ));
    }
    s
}
