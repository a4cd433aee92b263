//! Tiny word-level (de)serialiser for the warm-start state (`f64` as bits).
//!
//! A state lists its fields once, in one function over a [`Words`]: the
//! writer and the reader both implement it, so the order cannot differ.

use crate::types::SolverError;

/// Moves fields to or from words: [`WordWriter`] reads the fields and
/// appends them, [`WordReader`] overwrites them with the words read.
pub(crate) trait Words {
    fn f(&mut self, v: &mut f64) -> Result<(), SolverError>;
    fn b(&mut self, v: &mut bool) -> Result<(), SolverError>;
    fn fs(&mut self, v: &mut [f64]) -> Result<(), SolverError>;
    /// The rows of a matrix, in order.
    fn rows<const M: usize>(&mut self, rows: &mut [[f64; M]]) -> Result<(), SolverError> {
        rows.iter_mut().try_for_each(|r| self.fs(r))
    }
}

impl Words for WordWriter<'_> {
    fn f(&mut self, v: &mut f64) -> Result<(), SolverError> {
        WordWriter::f(self, *v);
        Ok(())
    }
    fn b(&mut self, v: &mut bool) -> Result<(), SolverError> {
        WordWriter::b(self, *v);
        Ok(())
    }
    fn fs(&mut self, v: &mut [f64]) -> Result<(), SolverError> {
        WordWriter::fs(self, v);
        Ok(())
    }
}

impl Words for WordReader<'_> {
    fn f(&mut self, v: &mut f64) -> Result<(), SolverError> {
        *v = WordReader::f(self)?;
        Ok(())
    }
    fn b(&mut self, v: &mut bool) -> Result<(), SolverError> {
        *v = WordReader::b(self)?;
        Ok(())
    }
    fn fs(&mut self, v: &mut [f64]) -> Result<(), SolverError> {
        WordReader::fs(self, v)
    }
}

/// Appends values to a `Vec<u64>`.
pub(crate) struct WordWriter<'a>(pub &'a mut Vec<u64>);

impl WordWriter<'_> {
    pub fn u(&mut self, v: u64) {
        self.0.push(v);
    }
    pub fn f(&mut self, v: f64) {
        self.0.push(v.to_bits());
    }
    pub fn b(&mut self, v: bool) {
        self.0.push(u64::from(v));
    }
    pub fn fs(&mut self, v: &[f64]) {
        self.0.extend(v.iter().map(|x| x.to_bits()));
    }
}

/// Reads values back in the order they were written.
pub(crate) struct WordReader<'a> {
    words: &'a [u64],
    pos: usize,
}

impl<'a> WordReader<'a> {
    pub fn new(words: &'a [u64]) -> Self {
        Self { words, pos: 0 }
    }
    pub fn u(&mut self) -> Result<u64, SolverError> {
        let v = *self
            .words
            .get(self.pos)
            .ok_or(SolverError::BadWarmState("truncated"))?;
        self.pos += 1;
        Ok(v)
    }
    pub fn f(&mut self) -> Result<f64, SolverError> {
        self.u().map(f64::from_bits)
    }
    pub fn b(&mut self) -> Result<bool, SolverError> {
        match self.u()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(SolverError::BadWarmState("bad flag")),
        }
    }
    pub fn fs(&mut self, out: &mut [f64]) -> Result<(), SolverError> {
        for v in out.iter_mut() {
            *v = self.f()?;
        }
        Ok(())
    }
    pub fn finish(&self) -> Result<(), SolverError> {
        if self.pos == self.words.len() {
            Ok(())
        } else {
            Err(SolverError::BadWarmState("trailing words"))
        }
    }
}
