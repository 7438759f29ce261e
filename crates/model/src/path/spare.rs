//! A force query's workspace kept between queries: the buffers of a [`Continuation`]
//! (which borrows its chain) held without the chain, so that a run of queries one by one
//! on a solver's paths (a history's unloading points) allocates one workspace, and each
//! query can start from the guesses of the ones before ([`Continuation::remember_queries`]).

use crate::chain::{Chain, ChainEval};

use super::PathSettings;
use super::guess::RecentQueries;
use super::system::Continuation;

/// The buffers of a [`Continuation`] kept between force queries (no chain borrowed).
pub struct Spare {
    n: usize,
    ev: ChainEval,
    state_ev: ChainEval,
    theta: Vec<f64>,
    mat: Vec<f64>,
    border: Vec<f64>,
    rhs: Vec<f64>,
    grad: Vec<f64>,
    work: Vec<f64>,
    open: Vec<usize>,
    query: [Vec<f64>; 4],
    recent: Option<RecentQueries>,
}

impl<'c, 'm> Continuation<'c, 'm> {
    /// A workspace for `chain` made of the buffers of `spare` (those of an earlier
    /// workspace of a chain with as many notches, [`Continuation::into_spare`]; new ones
    /// otherwise), with the stored force queries kept, and a chain evaluation workspace
    /// for the reported states.
    pub fn from_spare(
        chain: &'c Chain<'m>,
        settings: PathSettings,
        spare: Option<Spare>,
    ) -> (Self, ChainEval) {
        let n = chain.len();
        let Some(sp) = spare.filter(|sp| sp.n == n) else {
            return (Continuation::new(chain, settings), ChainEval::new(n));
        };
        let mut c = Continuation {
            chain,
            settings,
            n,
            f_scale: chain.model.force_scale_n,
            ev: sp.ev,
            theta: sp.theta,
            mat: sp.mat,
            border: sp.border,
            rhs: sp.rhs,
            grad: sp.grad,
            work: sp.work,
            open: sp.open,
            closed: 0,
            query: sp.query,
            recent: sp.recent,
        };
        c.ev.evaluations = 0;
        c.set_closed(0);
        (c, sp.state_ev)
    }

    /// The buffers of this workspace and of `state_ev`, for the next one
    /// ([`Continuation::from_spare`]): force queries one by one on the paths of one
    /// solver without allocating a workspace for each.
    pub fn into_spare(self, state_ev: ChainEval) -> Spare {
        Spare {
            n: self.n,
            ev: self.ev,
            state_ev,
            theta: self.theta,
            mat: self.mat,
            border: self.border,
            rhs: self.rhs,
            grad: self.grad,
            work: self.work,
            open: self.open,
            query: self.query,
            recent: self.recent,
        }
    }
}
