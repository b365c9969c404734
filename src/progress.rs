//! Progress of long passes, as a sink the caller passes in.
//!
//! A key design decision is that library passes never draw anything or
//! read the environment: each long pass takes a `&dyn Progress` and reports
//! its stages to it. [`Silent`] (the default of every caller but the
//! binary) does nothing; the binary passes a sink that draws indicatif
//! bars on a terminal and stays quiet in pipes and under
//! `LRC_NO_PROGRESS`.

/// Where a pass reports how far it is.
pub trait Progress: Sync {
    /// Starts a stage of `len` steps named `what` (such as `episodes`). The
    /// stage ends when the returned counter is dropped.
    fn stage(&self, what: &str, len: u64) -> Box<dyn Counter + '_>;
}

/// The steps done in one stage; shared by the threads of a parallel pass.
pub trait Counter: Sync {
    /// `n` more steps are done.
    fn inc(&self, n: u64);
}

/// Reports nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {
    fn stage(&self, _what: &str, _len: u64) -> Box<dyn Counter + '_> {
        Box::new(Silent)
    }
}

impl Counter for Silent {
    fn inc(&self, _n: u64) {}
}
