//! (analysis: next)
