//! The engine of the flat domains (plane, cylinder, torus): each line's Gaussian as a
//! quadratic form in the parameters, with the periodic images that matter.

mod line;
mod tile;
mod walk;

pub(crate) use line::Prepared;
#[cfg(test)]
pub(crate) use walk::for_each_sample;
pub(crate) use walk::{for_each_sample_with, Scratch};
