//! Test support shared by the workspace's test binaries; a dev-dependency only.
//!
//! - [`counting_allocator`]: counts a thread's allocations (the no-allocation tests)
//! - [`binary`]: checks a binary's `--help`
//! - `adapter` (feature `adapter`): the adapter's flight helpers (loopback, bounded runs)

#![deny(rustdoc::broken_intra_doc_links)]

#[cfg(feature = "adapter")]
pub mod adapter;
pub mod binary;
pub mod counting_allocator;
