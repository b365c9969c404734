//! Text renderings of what the passes return, for people: the passes
//! return data (a [`crate::dataset::TrainingSet`], a
//! [`crate::learn::GridReport`]) and never format reports themselves; the
//! binary prints what these functions draw.
//!
//! A key design decision is that a rendering is a pure function of its
//! values, so every output is byte-stable and testable as a string. The
//! teaching curve is drawn here (`teach`); the other SVG pictures stay
//! beside their data (`learn::heatmap`, `learn::svs`, `sim::picture`), all
//! drawn with [`crate::svg`].

pub mod demos;
pub mod loocv;
pub mod teach;
