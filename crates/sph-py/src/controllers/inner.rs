//! The sph-core scheme every controller holds and the capacity of its
//! delay line.

/// Capacity of every controller's delay line, samples: the model delay may
/// be at most `CAPACITY·ts`.
pub const CAPACITY: usize = 512;

/// The scheme type every binding holds.
pub(crate) type Inner = sph_core::AnyScheme<f64, CAPACITY>;
