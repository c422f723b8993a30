// Replaced by the metrics sources.
