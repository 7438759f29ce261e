//! One force from rest without the whole path: a loading query on a solver that has not
//! traced its loading path stops the trace at the query's tension when the state found
//! there is proven the only equilibrium at that tension (`uniqueness.rs`, docs/model.md
//! §5). The state is the one the full path gives, bit for bit (the same steps up to the
//! query, the same segment and guess), and it crosses nothing again.

use crate::error::Result;
use crate::path::{Path, PathSettings};
use crate::state::State;
use crate::uniqueness;

use super::Solver;

impl<'m> Solver<'m> {
    /// The loading state at `force` from a trace ended at the query, when the proof
    /// holds. Otherwise the path is traced on to its end and kept as the solver's loading
    /// path (the same trace the query would have started), and the state found on the
    /// way is returned with the full path's multiple-equilibria flag (`None` where the
    /// full path was traced again, `path/retrace.rs`: its steps are not those the state
    /// came from). Tried by the first query of a solver only: a solver asked again traces
    /// its whole path.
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
        // The state at the first point at or above the query, and whether it is proven.
        let mut found: Option<(State, bool)> = None;
        let mut tried = false;
        let mut watch = |path: &mut Path| {
            if tried || path.tension(path.len() - 1) < force {
                return false;
            }
            tried = true;
            path.finish();
            let Some(s) = path
                .first_crossing(force)
                .and_then(|c| Solver::finish(chain, settings, path, c, force).ok())
            else {
                return false;
            };
            let unique = uniqueness::prove_state(chain, &s).unique;
            found = Some((s, unique));
            unique
        };
        let path = super::trace_loading(self.model, chain, settings, &mut watch)?;
        let answer = match found {
            Some((mut s, true)) => {
                s.multiple_equilibria = false;
                self.answered_before_closure = true;
                return Ok(Some(s));
            }
            // The same steps up to the query: the same crossing, on the whole path.
            Some((mut s, false)) if !path.counts().traced_twice => {
                path.first_crossing(force).map(|c| {
                    s.multiple_equilibria = path.crosses_again_after(c, force);
                    s
                })
            }
            _ => None,
        };
        self.load.path = Some(path);
        Ok(answer)
    }
}
