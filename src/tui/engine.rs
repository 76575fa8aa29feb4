//! Carries out the App's effects: the scan job, and the studies (wired to `crate::study`).

use super::app::{Effect, Event};
use super::data::StudyMsg;
use super::scan::ScanJobs;
use super::Engine;
use crate::preset::Scenario;
use std::sync::mpsc::Sender;
use std::sync::Arc;

/// The live engine: one scan slot and the studies of the cases.
pub struct Workers {
    tx: Sender<Event>,
    scenario: Arc<Scenario>,
    scans: ScanJobs,
}

impl Workers {
    pub fn new(tx: Sender<Event>, scenario: Arc<Scenario>) -> Workers {
        Workers {
            tx,
            scenario,
            scans: ScanJobs::default(),
        }
    }
}

impl Engine for Workers {
    fn apply(&mut self, fx: Effect) {
        match fx {
            Effect::StartScan { generation, params } => {
                let tx = self.tx.clone();
                self.scans.start(
                    generation,
                    Arc::clone(&self.scenario),
                    params,
                    move |g, r| {
                        let _ = tx.send(Event::Scan(g, r.map(Box::new)));
                    },
                );
            }
            Effect::CancelScan => self.scans.cancel(),
            Effect::RunStudy { id, .. } => {
                let _ = self.tx.send(Event::Study(
                    id,
                    StudyMsg::Error("the study engine is not wired yet".into()),
                ));
            }
            Effect::PauseStudy { .. } | Effect::ResumeStudy { .. } => {}
        }
    }

    fn shutdown(&mut self) {
        self.scans.cancel();
    }
}

/// The three cases of the paper, in the order of the Tab key.
pub const CASES: [&str; 3] = ["inflow", "proximal", "proximal-distal"];

/// Opens the workbench for the command line's arguments.
pub fn launch(a: &crate::cli::tui_cmd::TuiArgs) -> Result<(), String> {
    let sc = crate::preset::resolve("network55").map_err(|e| e.to_string())?;
    let params = super::scan::ScanParams::nominal(&sc);
    let app = super::App::for_network(&sc.network, &CASES, params, super::theme::Theme::from_env());
    let (tx, rx) = super::channel();
    let mut workers = Workers::new(tx.clone(), Arc::new(sc));
    let _ = a;
    super::run(app, tx, rx, &mut workers).map_err(|e| format!("terminal: {e}"))
}
