//! Metrics (placeholder module tree; filled in by the metrics work).
