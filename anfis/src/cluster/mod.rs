//! Clustering for initial fuzzy systems: subtractive clustering ([`subclust`], MATLAB's
//! `subclust`) and fuzzy c-means ([`fcm`], MATLAB's `fcm`). Knows nothing about fuzzy
//! systems: data in, centres out ([`crate::train::clustered`] builds the systems).

pub mod fcm;
pub mod subclust;

pub use fcm::{fcm, Fcm, FcmOptions};
pub use subclust::{subclust, SubclustOptions, Subclusters};
