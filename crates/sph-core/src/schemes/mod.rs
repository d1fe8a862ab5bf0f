//! The control schemes: the [`Scheme`](crate::Scheme) trait and the names
//! of the schemes, the Smith frame they share, SP-H and the schemes it is
//! compared against, and [`AnyScheme`](crate::AnyScheme) over them all.

pub(crate) mod any;
pub(crate) mod dsmc_is;
pub(crate) mod predictor;
pub(crate) mod scheme;
pub(crate) mod scheme_name;
pub(crate) mod smith_frame;
pub(crate) mod sp;
pub(crate) mod sp_f;
pub(crate) mod sp_impact;
pub(crate) mod sp_pid;
pub(crate) mod sph;
