//! Tests of the evaluation internals: culling bounds, the float32 lanes and tiles, the
//! Gaussian's images and the sphere engine, each against the exact reference.

mod culling;
mod export;
mod gaussian;
mod lanes;
mod sphere;
