//! One force from rest without the whole path: a loading query on a solver that has not
//! traced its loading path stops the trace at the query's tension when the state found
//! there is proven the only equilibrium at that tension (`uniqueness.rs`, docs/model.md
//! §5). The state is the one the full path gives, bit for bit (the same steps up to the
//! query, the same segment and guess), and it crosses nothing again.

use crate::error::Result;
use crate::path::{Crossing, Path, PathSettings};
use crate::state::State;
use crate::uniqueness;

use super::Solver;

impl<'m> Solver<'m> {
    /// The loading state at `force` from a trace ended at the query, when the proof
    /// holds. Otherwise the path is traced on to its end and kept as the solver's loading
    /// path (the same trace the query would have started), and the state found on the
    /// way is returned with the full path's multiple-equilibria flag (`None` where the
    /// full trace is not the one the state came from: it was traced again, `path/retrace.rs`).
    /// Tried by the first query of a solver only: a solver asked again traces its whole
    /// path.
    pub(super) fn loading_before_closure(&mut self, force: f64) -> Result<Option<State>> {
        if self.load.path.is_some()
            || self.answered_before_closure
            || !self.settings.prove_single_queries
            || !(force > 0.0)
            || !uniqueness::applies(&self.load.chain)
        {
            return Ok(None);
        }
        let chain = &self.load.chain;
        let settings: PathSettings = self.settings;
        // The state at the first point at or above the query, that point, and the proof.
        let mut found: Option<(State, Crossing, usize, [f64; 2], bool)> = None;
        let mut tried = false;
        let mut watch = |path: &mut Path| {
            let k = path.len() - 1;
            if tried || path.tension(k) < force {
                return false;
            }
            tried = true;
            path.finish();
            let Some(c) = path.first_crossing(force) else {
                return false;
            };
            let Ok(s) = Solver::finish(chain, settings, path, c, force) else {
                return false;
            };
            let unique = uniqueness::prove_state(chain, &s).unique;
            found = Some((s, c, k, [path.tension(k), path.f_app1(k)], unique));
            unique
        };
        let path = super::trace_loading(self.model, chain, settings, &mut watch)?;
        let Some((mut s, c, k, at_k, unique)) = found else {
            self.load.path = Some(path);
            return Ok(None);
        };
        if unique {
            s.multiple_equilibria = false;
            self.answered_before_closure = true;
            return Ok(Some(s));
        }
        // The whole path, if it is the one the state was found on (no retrace).
        let same = k < path.len()
            && path.tension(k).to_bits() == at_k[0].to_bits()
            && path.f_app1(k).to_bits() == at_k[1].to_bits()
            && path.first_crossing(force) == Some(c);
        let answer = same.then(|| {
            s.multiple_equilibria = path.crosses_again_after(c, force);
            s
        });
        self.load.path = Some(path);
        Ok(answer)
    }
}
