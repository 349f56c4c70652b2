//! The hash maps of the model's and the lowering's tables, keyed by names
//! and small ids: rustc's FxHash (crate `rustc-hash`). The standard
//! `RandomState` (SipHash-1-3) resists hash flooding, which a model read from
//! the user's own file does not need, and it was a quarter of the lowering
//! time of large problems (every name of every statement is looked up).

pub(crate) use rustc_hash::{FxHashMap as FastMap, FxHashSet as FastSet};
