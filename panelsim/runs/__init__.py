"""A case -> a Dataset: the case dataclasses (:mod:`.cases`), towed foils and steady flow
(:mod:`.prescribed`), the self-propelled swimmer (:mod:`.swimmer`), its steady-state policies
(:mod:`.steady_state`), time-series recording (:mod:`.recording`) and the output metrics
(:mod:`.metrics`)."""
