"""After a run: flow fields from snapshots (:mod:`.flowfield`) and the figures
(:mod:`.plotting`)."""
