//! Plots: the one place where figures are drawn. [`svg`] writes dependency-free SVG line charts and 2-D scenes;
//! every study builds a [`svg::Plot`] and picks one of its layouts.

pub mod svg;

pub use svg::{Plot, Series};
