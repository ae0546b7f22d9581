//! The bindings as the browser sees them, against the native core.

mod input;
mod surface;
