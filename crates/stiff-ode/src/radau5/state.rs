//! The Radau5 state carried between steps and between `integrate` calls
//! (the warm start), and its word format for `save_warm`/`restore_warm`.

use super::newton::sparse_rows;
use crate::system::{MAX_KEY, MAX_QUAD};
use crate::types::SolverError;
use crate::warm::{WordReader, WordWriter, Words};

/// First word of a saved state: "RADAU5", format 2.
const MAGIC: u64 = 0x5241_4441_5535_0002;

/// State carried between steps and between `integrate` calls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Warm<const N: usize> {
    /// Step size proposed for the next step (`0` = unknown).
    pub(super) h: f64,
    /// Jacobian `df/dy` (valid if `jac_valid`); set with [`set_jac`](Self::set_jac).
    pub(super) jac: [[f64; N]; N],
    /// The [`sparse_rows`] of `jac` (derived from it, not saved).
    pub(super) sparse_rows: u64,
    pub(super) jac_valid: bool,
    /// Recompute the Jacobian at the next step start.
    pub(super) need_jac: bool,
    /// Step size the LU factors were computed with (`0` = no valid LU).
    pub(super) h_lu: f64,
    /// Last accepted step size and error (Gustafsson controller history).
    pub(super) h_acc: f64,
    pub(super) err_acc: f64,
    pub(super) have_hist: bool,
    /// Newton convergence-rate estimate carried between steps.
    pub(super) faccon: f64,
    /// Last Newton contraction factor.
    pub(super) theta: f64,
    /// Collocation polynomial of the last accepted step (Newton divided
    /// differences on nodes 0, c1, c2, 1 of the unit interval), used to
    /// extrapolate starting values for the next Newton iteration.
    pub(super) cont: [[f64; N]; 4],
    pub(super) cont_h: f64,
    pub(super) cont_t1: f64,
    pub(super) cont_y1: [f64; N],
    pub(super) cont_valid: bool,
    /// Start time of the step whose collocation polynomial `cont` is
    /// (`cont_t1 = cont_t0 + cont_h` up to rounding).
    pub(super) cont_t0: f64,
    /// `d g / d y` of the quadrature integrands (rows) from the last FD
    /// Jacobian, used to carry the integrands of the last Newton iterate to
    /// the converged stages (valid if `gjac_valid`).
    pub(super) gjac: [[f64; N]; MAX_QUAD],
    pub(super) gjac_valid: bool,
    /// Quadrature integrands at the nodes `0, c1, c2, 1` of that step (for
    /// the dense output of the quadratures); `gq0_valid` for node 0.
    pub(super) gq: [[f64; MAX_QUAD]; 4],
    pub(super) gq0_valid: bool,
    /// No step accepted since reset/event (first-step heuristics apply).
    pub(super) first: bool,
    /// The step `[cont_t0, cont_t1]` went past the time the last call
    /// returned, which answered from its dense output; the next continuing
    /// call resumes it. `pend_q0`/`pend_q1` are the quadratures at its ends.
    pub(super) pend: bool,
    pub(super) pend_q0: [f64; MAX_QUAD],
    pub(super) pend_q1: [f64; MAX_QUAD],
    /// What the last call returned (time, state, quadratures) and the
    /// system's continuation key there (`ret_valid`: a key was given).
    pub(super) ret_valid: bool,
    pub(super) ret_t: f64,
    pub(super) ret_y: [f64; N],
    pub(super) ret_q: [f64; MAX_QUAD],
    pub(super) key: [f64; MAX_KEY],
    /// `f` and the quadrature integrands where the next continuing call
    /// starts its steps: at the end `(cont_t1, cont_y1)` of the pending step
    /// if `pend` (from its last stage), else at `(ret_t, ret_y)` (after a
    /// quiescent interval of a time-invariant system, or a call answered at
    /// the pending step's end).
    pub(super) f_end: [f64; N],
    pub(super) g_end: [f64; MAX_QUAD],
    pub(super) f_end_valid: bool,
}

impl<const N: usize> Warm<N> {
    /// The state of a solver that has not stepped yet.
    pub(super) fn new() -> Self {
        Self {
            h: 0.0,
            jac: [[0.0; N]; N],
            sparse_rows: 0,
            jac_valid: false,
            need_jac: false,
            h_lu: 0.0,
            h_acc: 0.0,
            err_acc: 0.0,
            have_hist: false,
            faccon: 1.0,
            theta: 0.0,
            cont: [[0.0; N]; 4],
            cont_h: 0.0,
            cont_t1: 0.0,
            cont_y1: [0.0; N],
            cont_valid: false,
            cont_t0: 0.0,
            gjac: [[0.0; N]; MAX_QUAD],
            gjac_valid: false,
            gq: [[0.0; MAX_QUAD]; 4],
            gq0_valid: false,
            first: true,
            pend: false,
            pend_q0: [0.0; MAX_QUAD],
            pend_q1: [0.0; MAX_QUAD],
            ret_valid: false,
            ret_t: 0.0,
            ret_y: [0.0; N],
            ret_q: [0.0; MAX_QUAD],
            key: [0.0; MAX_KEY],
            f_end: [0.0; N],
            g_end: [0.0; MAX_QUAD],
            f_end_valid: false,
        }
    }

    /// Takes `jac` as the Jacobian, with its structure.
    pub(super) fn set_jac(&mut self, jac: [[f64; N]; N]) {
        self.jac = jac;
        self.sparse_rows = sparse_rows(&jac);
    }

    /// Forgets everything that depends on the rhs (after an event) but keeps
    /// the step size `h`.
    pub(super) fn fresh_start(&mut self, h: f64) {
        self.h = h;
        self.jac_valid = false;
        self.need_jac = false;
        self.h_lu = 0.0;
        self.have_hist = false;
        self.faccon = 1.0;
        self.theta = 0.0;
        self.cont_valid = false;
        self.first = true;
    }

    /// Moves every field after the header to or from `io`, in the order of
    /// the format ([`MAGIC`]).
    fn words(&mut self, io: &mut impl Words) -> Result<(), SolverError> {
        io.f(&mut self.h)?;
        io.rows(&mut self.jac)?;
        io.b(&mut self.jac_valid)?;
        io.b(&mut self.need_jac)?;
        io.f(&mut self.h_lu)?;
        io.f(&mut self.h_acc)?;
        io.f(&mut self.err_acc)?;
        io.b(&mut self.have_hist)?;
        io.f(&mut self.faccon)?;
        io.f(&mut self.theta)?;
        io.rows(&mut self.cont)?;
        io.f(&mut self.cont_h)?;
        io.f(&mut self.cont_t1)?;
        io.fs(&mut self.cont_y1)?;
        io.b(&mut self.cont_valid)?;
        io.b(&mut self.first)?;
        io.f(&mut self.cont_t0)?;
        io.rows(&mut self.gjac)?;
        io.b(&mut self.gjac_valid)?;
        io.rows(&mut self.gq)?;
        io.b(&mut self.gq0_valid)?;
        io.b(&mut self.pend)?;
        io.fs(&mut self.pend_q0)?;
        io.fs(&mut self.pend_q1)?;
        io.b(&mut self.ret_valid)?;
        io.f(&mut self.ret_t)?;
        io.fs(&mut self.ret_y)?;
        io.fs(&mut self.ret_q)?;
        io.fs(&mut self.key)?;
        io.fs(&mut self.f_end)?;
        io.fs(&mut self.g_end)?;
        io.b(&mut self.f_end_valid)
    }

    /// Appends the words of this state (format [`MAGIC`]).
    pub(super) fn write_words(&self, out: &mut Vec<u64>) {
        let mut o = WordWriter(out);
        o.u(MAGIC);
        o.u(N as u64);
        // (writing cannot fail)
        let _ = { *self }.words(&mut o);
    }

    /// Reads a state written by [`write_words`](Self::write_words).
    pub(super) fn read_words(words: &[u64]) -> Result<Self, SolverError> {
        let mut r = WordReader::new(words);
        if r.u()? != MAGIC {
            return Err(SolverError::BadWarmState("not a Radau5 warm state"));
        }
        if r.u()? != N as u64 {
            return Err(SolverError::BadWarmState("state dimension differs"));
        }
        let mut w = Warm::new();
        w.words(&mut r)?;
        r.finish()?;
        w.sparse_rows = sparse_rows(&w.jac);
        if w.pend && !(w.cont_valid && w.cont_h > 0.0) {
            return Err(SolverError::BadWarmState("pending step without polynomial"));
        }
        Ok(w)
    }
}
