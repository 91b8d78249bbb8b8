//! The soil as a homogeneous elastic half-space by time-domain boundary elements (paper Eq. 1):
//! the 3D Stokes fundamental solution with constant-in-time tractions and linear-in-time
//! displacements, 9-node quadrilaterals on the surface, time marching over the lags the kernels'
//! compact support leaves non-zero.

pub mod coupling;
pub mod element;
pub mod ground;
pub mod kernels;
pub mod lags;
pub mod lattice;
pub mod marching;
