//! A 2D schematic of a network's tree: one polyline per artery, from its start to its end, in a
//! normalised frame (the unit square, x to the viewer's right, y up — the frame of ratatui's
//! `Canvas` and of a plot). The network figures (`pulsescope figures`) and the workbench's
//! network view draw it.
//!
//! The 55-artery networks (`network55`, `network55-paper-beta`, same topology) share the fixed,
//! hand-written layout `presets/network55-layout.toml`: an anatomical front view (head up, legs
//! down, aorta down the middle, the patient's right on the viewer's left). Every other network
//! (benchmarks, ADAN56, preset files) gets a tree layout generated from its topology: nodes by
//! generation (depth from the inlet, top to bottom), leaves spread left to right in depth-first
//! order, each inner node centred over its daughters.

use super::PresetError;
use crate::network::{End, Network, Start};
use serde::Deserialize;

/// The fixed layout file of the 55-artery networks.
const NETWORK55_LAYOUT: &str = include_str!("../../presets/network55-layout.toml");
const NETWORK55_ORIGIN: &str = "builtin:network55-layout";

/// Largest gap [frame units] allowed between a parent's last point and a daughter's first.
pub const JOIN_TOLERANCE: f64 = 1e-6;

/// Where a layout comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LayoutSource {
    /// A layout file (its origin, e.g. `builtin:network55-layout`).
    Fixed(String),
    /// Generated from the topology by generation (depth).
    Generated,
}

/// A network's schematic: `segments[k]` is the polyline (at least two points, in the unit
/// square) of the artery with the given user id, in the network's vessel order.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The network it was made for.
    pub network: String,
    pub source: LayoutSource,
    pub segments: Vec<(u32, Vec<(f64, f64)>)>,
}

impl Layout {
    /// The polyline of artery `id`.
    pub fn segment(&self, id: u32) -> Option<&[(f64, f64)]> {
        self.segments
            .iter()
            .find(|(i, _)| *i == id)
            .map(|(_, p)| p.as_slice())
    }

    /// The bounding box `((x_min, x_max), (y_min, y_max))` of all points.
    pub fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let mut b = (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        );
        for (x, y) in self.segments.iter().flat_map(|(_, p)| p.iter()) {
            b.0 .0 = b.0 .0.min(*x);
            b.0 .1 = b.0 .1.max(*x);
            b.1 .0 = b.1 .0.min(*y);
            b.1 .1 = b.1 .1.max(*y);
        }
        b
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLayout {
    networks: Vec<String>,
    #[serde(default)]
    artery: Vec<RawSegment>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSegment {
    id: u32,
    points: Vec<[f64; 2]>,
}

/// The layout of a network given by name: a built-in preset or a preset file (as
/// [`super::resolve`] takes it).
pub fn layout_for(network_name: &str) -> Result<Layout, PresetError> {
    let scenario = super::resolve(network_name)?;
    layout_of(&scenario.network)
}

/// The layout of `network`: the fixed 55-artery layout when the network is one of the names it
/// is written for (validated against this network's topology), else a generated tree layout.
pub fn layout_of(network: &Network) -> Result<Layout, PresetError> {
    let raw = parse_raw(NETWORK55_LAYOUT, NETWORK55_ORIGIN)?;
    if raw.networks.contains(&network.name) {
        validate(raw, network, NETWORK55_ORIGIN)
    } else {
        Ok(generated(network))
    }
}

/// Parses a layout file's text and validates it against `network` (`origin` names the file).
pub fn parse_layout(text: &str, origin: &str, network: &Network) -> Result<Layout, PresetError> {
    validate(parse_raw(text, origin)?, network, origin)
}

fn parse_raw(text: &str, origin: &str) -> Result<RawLayout, PresetError> {
    toml::from_str(text).map_err(|e| super::syntax_error(origin, text, &e))
}

fn invalid(origin: &str, field: String, value: String, allowed: &str) -> PresetError {
    PresetError::Invalid {
        origin: origin.to_string(),
        field,
        value,
        allowed: allowed.to_string(),
    }
}

fn validate(raw: RawLayout, net: &Network, origin: &str) -> Result<Layout, PresetError> {
    let mut by_vessel: Vec<Option<Vec<(f64, f64)>>> = vec![None; net.vessels.len()];
    for (k, seg) in raw.artery.iter().enumerate() {
        let field = format!("artery[{k}].id");
        let Some(v) = net.index_of(seg.id) else {
            let ids: Vec<String> = net.vessels.iter().map(|v| v.id.to_string()).collect();
            let allowed = format!("an artery id of network `{}`: {}", net.name, ids.join(", "));
            return Err(invalid(origin, field, seg.id.to_string(), &allowed));
        };
        if by_vessel[v].is_some() {
            let allowed = "each artery once";
            return Err(invalid(origin, field, seg.id.to_string(), allowed));
        }
        if seg.points.len() < 2 {
            let field = format!("artery[id={}].points", seg.id);
            let value = format!("{} point(s)", seg.points.len());
            return Err(invalid(origin, field, value, "at least two [x, y] points"));
        }
        for (p, [x, y]) in seg.points.iter().enumerate() {
            for (axis, c) in [("x", x), ("y", y)] {
                if !(c.is_finite() && (0.0..=1.0).contains(c)) {
                    let field = format!("artery[id={}].points[{p}].{axis}", seg.id);
                    let allowed = "a finite number in [0, 1] (the unit square)";
                    return Err(invalid(origin, field, c.to_string(), allowed));
                }
            }
        }
        by_vessel[v] = Some(seg.points.iter().map(|[x, y]| (*x, *y)).collect());
    }
    let mut segments = Vec::with_capacity(net.vessels.len());
    for (v, pts) in by_vessel.into_iter().enumerate() {
        let Some(pts) = pts else {
            let field = format!("artery[id={}]", net.vessels[v].id);
            let allowed = format!("a polyline for every artery of network `{}`", net.name);
            return Err(PresetError::Missing {
                origin: origin.to_string(),
                field,
                expected: allowed,
            });
        };
        segments.push((net.vessels[v].id, pts));
    }
    check_joins(&segments, net, origin)?;
    Ok(Layout {
        network: net.name.clone(),
        source: LayoutSource::Fixed(origin.to_string()),
        segments,
    })
}

/// Every daughter starts where its parent (each vessel ending at its start junction) ends.
fn check_joins(
    segments: &[(u32, Vec<(f64, f64)>)],
    net: &Network,
    origin: &str,
) -> Result<(), PresetError> {
    for (v, vessel) in net.vessels.iter().enumerate() {
        let Start::Junction(j) = vessel.start else {
            continue;
        };
        let first = segments[v].1[0];
        for &parent in &net.junctions[j].incoming {
            let Some(&last) = segments[parent].1.last() else {
                continue;
            };
            let gap = (first.0 - last.0).hypot(first.1 - last.1);
            if !(gap <= JOIN_TOLERANCE) {
                let field = format!("artery[id={}].points[0]", vessel.id);
                let value = format!("[{}, {}]", first.0, first.1);
                let allowed = format!(
                    "the last point [{}, {}] of its parent, artery {} (within {JOIN_TOLERANCE})",
                    last.0, last.1, net.vessels[parent].id
                );
                return Err(invalid(origin, field, value, &allowed));
            }
        }
    }
    Ok(())
}

/// A tree layout from the topology: node k's depth is the number of vessels on the longest path
/// from the inlet (y = 1 at the inlet, 0 at the deepest node), leaves are spread evenly across
/// x in depth-first order and an inner node sits at the mean x of its daughters' end nodes.
/// Nodes: the inlet, then the junctions, then the outlets.
fn generated(net: &Network) -> Layout {
    let n_j = net.junctions.len();
    let start_node = |s: Start| match s {
        Start::Inlet => 0,
        Start::Junction(j) => 1 + j,
    };
    let end_node = |e: End| match e {
        End::Junction(j) => 1 + j,
        End::Outlet(k) => 1 + n_j + k,
    };
    let n_nodes = 1 + n_j + net.outlets.len();
    // Depth: vessels are in topological order, so one pass gives the longest path.
    let mut depth = vec![0usize; n_nodes];
    for v in &net.vessels {
        let (a, b) = (start_node(v.start), end_node(v.end));
        depth[b] = depth[b].max(depth[a] + 1);
    }
    // Spanning tree: a node's first incoming vessel is its tree parent.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n_nodes];
    let mut placed = vec![false; n_nodes];
    placed[0] = true;
    for v in &net.vessels {
        let (a, b) = (start_node(v.start), end_node(v.end));
        if !placed[b] {
            placed[b] = true;
            children[a].push(b);
        }
    }
    let mut x = vec![0.0; n_nodes];
    let mut next_leaf = 0usize;
    place(0, &children, &mut x, &mut next_leaf);
    let max_depth = depth.iter().copied().max().unwrap_or(1).max(1) as f64;
    let leaves = next_leaf.max(1) as f64;
    // Leaves at (k + 1/2) / leaves: a one-vessel network is a vertical line in the middle.
    let pos = |k: usize| ((x[k] + 0.5) / leaves, 1.0 - depth[k] as f64 / max_depth);
    let segments = net
        .vessels
        .iter()
        .map(|v| (v.id, vec![pos(start_node(v.start)), pos(end_node(v.end))]))
        .collect();
    Layout {
        network: net.name.clone(),
        source: LayoutSource::Generated,
        segments,
    }
}

/// Depth-first placement (iterative, so deep trees cannot overflow the stack): leaves take the
/// next slot, inner nodes the mean of their children.
fn place(root: usize, children: &[Vec<usize>], x: &mut [f64], next_leaf: &mut usize) {
    let mut stack = vec![(root, false)];
    while let Some((node, done)) = stack.pop() {
        if children[node].is_empty() {
            x[node] = *next_leaf as f64;
            *next_leaf += 1;
        } else if done {
            let c = &children[node];
            x[node] = c.iter().map(|&k| x[k]).sum::<f64>() / c.len() as f64;
        } else {
            stack.push((node, true));
            for &c in children[node].iter().rev() {
                stack.push((c, false));
            }
        }
    }
}
