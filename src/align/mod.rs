//! Alignment (docs/design.md §8): placing a target's fundamental region in the hyperbolic plane of a
//! map, proven by an explicit isomorphism of the subgroups.

pub mod chain;
pub mod cut;
pub mod driver;
pub mod matching;
pub mod search;
pub mod transport;

pub use search::{
    AlignFailure, Alignment, ConeVector, FailureReason, SearchLimits, Tiling, align, align_in,
    align_on,
};

#[cfg(test)]
mod tests;
