//! The JavaScript API of SPEC.md: thin wasm-bindgen classes over the core, one file a
//! concern: arguments in (`convert`), results out (`output`), the two surface classes, and the
//! real-data readers (`input`). The TypeScript declarations of what they read and build by
//! hand are in `types.d.ts`.

mod convert;
mod height_field;
mod input;
mod output;
mod surface;
#[cfg(test)]
mod tests;

#[wasm_bindgen::prelude::wasm_bindgen(typescript_custom_section)]
const TYPES: &str = include_str!("types.d.ts");
