//! The workbench's extra views, as state: which views are on ([`Views`]: the path view in the
//! waveform pane, the network map in the left pane and its colour statistic) and the tree's
//! shape they draw ([`Topology`]).
//!
//! - the path view: the selected quantity along the path from the aortic root to the
//!   selected artery, mean ± std and nominal, against path distance ([`PathPoint`]);
//! - the network view: the schematic of `preset::layout`, arteries coloured by the mean, the
//!   std or one first-order Sobol' index of the selected quantity.

use super::keys::ViewKey;
use crate::preset::Layout;

/// What the network view colours the arteries by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NetColor {
    #[default]
    Mean,
    Std,
    /// The first-order Sobol' index of input `i` (the visible study's order).
    Sobol(usize),
}

/// Which views are on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Views {
    /// The waveform pane shows the path view.
    pub path: bool,
    /// The left pane shows the network instead of the tree.
    pub network: bool,
    pub color: NetColor,
}

/// The tree's shape, for the path and network views.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Topology {
    /// Per artery (network order), the artery feeding it ([`Network::parent`]; `None` at the
    /// root).
    ///
    /// [`Network::parent`]: crate::network::Network::parent
    pub parent: Vec<Option<usize>>,
    /// Per artery, the arteries from the root to it ([`Network::path_to`]).
    ///
    /// [`Network::path_to`]: crate::network::Network::path_to
    pub paths: Vec<Vec<usize>>,
    /// Per artery, the distance from the aortic root to its midpoint [m].
    pub distance_m: Vec<f64>,
    /// Per artery, its length [m].
    pub length_m: Vec<f64>,
    /// The schematic, when the network has one (`preset::layout_of`).
    pub layout: Option<Layout>,
}

impl Topology {
    pub fn of(net: &crate::network::Network) -> Topology {
        let parent = (0..net.vessels.len()).map(|v| net.parent(v)).collect();
        let paths = (0..net.vessels.len()).map(|v| net.path_to(v)).collect();
        let distance_m = crate::study::stats::artery_info(net)
            .iter()
            .map(|a| a.path_distance_m)
            .collect();
        Topology {
            parent,
            paths,
            distance_m,
            length_m: net.vessels.iter().map(|v| v.length_m).collect(),
            layout: crate::preset::layout_of(net).ok(),
        }
    }

    /// Where artery `v` starts and ends along the path from the root [m] (`None` for an
    /// artery of unknown length).
    pub fn extent_m(&self, v: usize) -> Option<(f64, f64)> {
        let (mid, len) = (*self.distance_m.get(v)?, *self.length_m.get(v)?);
        (mid.is_finite() && len.is_finite() && len > 0.0)
            .then_some((mid - 0.5 * len, mid + 0.5 * len))
    }

    /// The arteries from the root to `v`, root first (just `v` for an unknown artery).
    pub fn path_to(&self, v: usize) -> Vec<usize> {
        self.paths.get(v).cloned().unwrap_or_else(|| vec![v])
    }
}

impl Views {
    /// Applies a view key (`v` path view, `n` network view, `c` the network's colour
    /// statistic over `inputs` inputs).
    pub fn act(&mut self, k: ViewKey, inputs: usize) {
        match k {
            ViewKey::Path => self.path = !self.path,
            ViewKey::Network => self.network = !self.network,
            ViewKey::Colour => {
                self.color = match self.color {
                    NetColor::Mean => NetColor::Std,
                    NetColor::Std if inputs > 0 => NetColor::Sobol(0),
                    NetColor::Sobol(i) if i + 1 < inputs => NetColor::Sobol(i + 1),
                    NetColor::Std | NetColor::Sobol(_) => NetColor::Mean,
                };
            }
        }
    }
}

/// One artery of the path view: distance [m], mean and std (or a scan value), nominal (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    pub artery: usize,
    pub distance_m: f64,
    pub mean: Option<f64>,
    pub std: Option<f64>,
    pub nominal: Option<f64>,
}
