//! Stage 10's hop cycle: the plug-in that follows one ([`Plugin::hops_mut`]: the traverse,
//! [`super::traverse`]) called after the tracker ([`Plugin::track_cycle`]); then every other
//! plug-in's [`Plugin::track_hops`] on its hops (the footprints dig a recorded hop's crater),
//! their [`Plugin::restart`] when a hop starts, the recorder told a recorded hop and the
//! progress the phase entered.

use super::Run;
use super::summary::StopReason;
use crate::recorder::{Progress, Recorder};
use std::ops::ControlFlow;

impl Run {
    /// Follow the hop cycle after the step (none without a plug-in that cycles).
    pub(super) fn follow_cycle(
        &mut self,
        mut recorder: Option<&mut (dyn Recorder + '_)>,
        progress: Option<&mut (dyn Progress + '_)>,
    ) -> ControlFlow<StopReason> {
        let list = &mut self.plugins.0;
        let Some(i) = list.iter_mut().position(|p| p.hops_mut().is_some()) else {
            return ControlFlow::Continue(());
        };
        let (before, rest) = list.split_at_mut(i);
        let Some((cycle, after)) = rest.split_first_mut() else {
            return ControlFlow::Continue(());
        };
        let left = self.tracker.left_terrain;
        let (w, books, loads, clock) = (&mut self.w, &mut self.books, &self.loads, self.clock);
        let Some(entered) = cycle.track_cycle(w, books, clock, loads, left) else {
            return ControlFlow::Break(StopReason::BodiesMissing);
        };
        let Some(hops) = cycle.hops_mut() else {
            return ControlFlow::Continue(());
        };
        for p in before.iter_mut().chain(after.iter_mut()) {
            if let Err(e) = p.track_hops(w, loads, hops, clock, recorder.as_deref_mut()) {
                self.error = Some(e);
            }
        }
        if let Some(e) = entered {
            if e.hop_starts {
                for p in before.iter_mut().chain(after.iter_mut()) {
                    p.restart(w);
                }
            }
            let recorded = e.recorded.then(|| hops.last()).flatten();
            if let (Some(r), Some(h)) = (recorder, recorded) {
                r.hop(h);
            }
            if let Some(p) = progress {
                p.phase(hops.len() + 1, e.planned, e.name, recorded);
            }
        }
        ControlFlow::Continue(())
    }
}
